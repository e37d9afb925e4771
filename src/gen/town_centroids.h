#pragma once
// The bundled town centroids (data/town_centroids_maebashi_sakai.csv, CC BY 4.0,
// Geolonia "japanese-addresses" from MLIT data; see data/README.md).
#include <string>
#include <vector>

namespace nctd::gen {

struct TownCentroid {
  std::string city;  // "Maebashi" or "Sakai"
  std::string ward;  // empty for Maebashi
  std::string town;
  double lat = 0, lng = 0;
};

// Directory holding the bundled data: $NCTD_DATA_DIR when set and non-empty,
// else the repository's data/ (compile definition NCTD_DATA_DIR).
std::string data_dir();

// All towns of `city` in file order. Throws InputError naming the file when
// it cannot be read or a row is malformed, or when the city has no towns.
std::vector<TownCentroid> load_town_centroids(const std::string& city);

}  // namespace nctd::gen
