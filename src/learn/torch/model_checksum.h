#pragma once
// `nctd model-checksum FILE...` (issue 31, item 21): gives a model file
// written before model files carried a checksum (the shipped models/) its
// CRC-32, without changing a weight.
#include <string>

namespace nctd::learn {

// A file that records its checksums is loaded, which verifies them, and left
// as it is. A file without: loaded, saved again beside itself with the same
// meta, weights and (for a training checkpoint) optimiser state plus their
// CRC-32s, loaded back (verifying them), compared with the first load
// (every parameter and buffer bitwise, the meta, the optimiser state), and
// only then renamed over the file. Returns a line saying which; InputError
// naming the file when it is no model file or its checksum does not match.
std::string add_model_checksum(const std::string& path);

}  // namespace nctd::learn
