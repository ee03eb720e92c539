#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace onion {

// A restart file: the resolved input and named arrays and scalars that together hold the
// complete state of a run. Values are stored as IEEE doubles, bit for bit, so a restarted
// run continues exactly; integers (step counts, shell orders) are exact below 2^53.
struct Checkpoint {
  std::string config_toml;
  std::string source_file;  // the input file of the original run, for its summary
  std::map<std::string, std::vector<double>> arrays;
  std::map<std::string, double> scalars;

  // The scalar `name`; throws InputError naming the file if it is missing.
  [[nodiscard]] double scalar(const std::string& name) const;
  [[nodiscard]] const std::vector<double>& array(const std::string& name) const;
  std::filesystem::path source;  // the file it was read from, for messages
};

// Written under a temporary name and renamed into place: a kill during the write leaves the
// previous checkpoint intact.
void write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint);

// Throws InputError (one line, naming the file) if it is missing or not a checkpoint.
Checkpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace onion
