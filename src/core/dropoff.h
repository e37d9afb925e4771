#pragma once
// Drop-off days (SPEC §8, docs/DROPOFF.md) as their pick-up form: the day
// mirrored in time, which Instance::pickup_form() holds. A drop-off route
// facility -> r1 -> ... -> rm -> facility with home arrival times d is the
// pick-up route rm -> ... -> r1 with pickup times origin - d - task: the
// sequence, window, visiting, seat and pair rules, the waiting and so the
// OT are those of the mirror, exactly. Every solver plans the pick-up form;
// these maps carry plans across, and the evaluator scores a drop-off plan
// through them (one source of truth).
#include "core/evaluator.h"
#include "core/instance.h"
#include "core/objective.h"
#include "core/solution.h"

namespace nctd {

// A route or plan of the drop-off day `day` as one of day.pickup_form(), and back.
Route to_pickup_form(const Instance& day, const Route& route);
Route from_pickup_form(const Instance& day, const Route& route);
Solution to_pickup_form(const Instance& day, Solution plan);
Solution from_pickup_form(const Instance& day, Solution plan);

// What evaluate() does with a drop-off day: the mirrored plan scored on the
// pick-up form, the schedule mapped back (drop-off times in route order,
// depart = the latest departure, return, rides from the departure) and each
// violation told in drop-off words.
Evaluation evaluate_dropoff(const Instance& day, const Solution& plan, const Objective& objective);

}  // namespace nctd
