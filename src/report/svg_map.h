#pragma once
// The report's maps as inline SVG (report/html.h): the day's map (every route, every user, the users left out)
// and a small map of one route for its driver sheet. Both are drawn from the plan view with the same projection
// rule and the same colours (route_colour), so a driver finds on their sheet the line they saw on the overview.
#include <string>

#include "report/plan_view.h"

namespace nctd::report {

// Whether the day can be drawn at all: it needs coordinates and the facility.
bool has_map(const PlanView& v);

// The whole day: id="map"; a note instead of the SVG when the day has no coordinates.
std::string day_map_svg(const PlanView& v);

// One route (index into v.routes), zoomed to its own homes and the facility, each stop numbered in pickup
// order inside its marker: class="route-map" data-route="R". "" when the day has no coordinates.
std::string route_map_svg(const PlanView& v, int route);

}  // namespace nctd::report
