// Dataset folders: which input files a `bguard bench run --datasets DIR` covers.
#pragma once

#include <string>
#include <vector>

namespace bguard::harness {

/// One input instance of a dataset.
struct Instance {
  std::string dataset;  ///< dataset name (manifest "dataset"/"name", else the folder name)
  std::string name;     ///< file stem, unique within the dataset
  std::string file;     ///< absolute path of the input .json
};

/// Lists the instances of a dataset folder, sorted by name. With a
/// manifest.json (bguard gen, issue 4) its "instances" list (strings or
/// objects with "file"/"path"/"name") decides which files belong to the set;
/// without one, every *.json file except manifest.json does. Throws IoError if
/// the folder or a listed file does not exist, or two files share a stem.
std::vector<Instance> list_dataset(const std::string& dir);

}  // namespace bguard::harness
