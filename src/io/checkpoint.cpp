#include "onion/io/checkpoint.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

#include "hdf5_file.hpp"
#include "onion/core/error.hpp"

namespace onion {

using namespace io_detail;

namespace {

constexpr const char* format_tag = "onion checkpoint 1";

std::vector<double> read_vector(hid_t dataset, const std::string& name) {
  const Handle space(H5Dget_space(dataset), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<double> values(n > 0 ? static_cast<std::size_t>(n) : 0);
  if (!values.empty() &&
      H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw std::runtime_error(
        fmt::format("dataset {} unreadable or damaged (its checksum does not match)", name));
  return values;
}

std::string read_string(hid_t dataset) {
  const Handle type(H5Dget_type(dataset), H5Tclose);
  char* text = nullptr;
  if (H5Dread(dataset, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) < 0 || text == nullptr)
    throw std::runtime_error("unreadable string");
  std::string value(text);
  H5free_memory(text);
  return value;
}

// HDF5's checksum filters cover chunked data, not the heap that holds a variable-length string,
// so the strings carry their own CRC-32 (zlib) in an attribute.
constexpr const char* string_checksum = "crc32";

std::uint32_t crc32_of(const std::string& text) {
  uLong crc = crc32(0L, Z_NULL, 0);
  for (std::size_t at = 0; at < text.size();) {
    const auto piece = static_cast<uInt>(std::min<std::size_t>(text.size() - at, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(text.data() + at), piece);
    at += piece;
  }
  return static_cast<std::uint32_t>(crc);
}

void checked_string_dataset(const H5Writer& w, hid_t parent, const char* name,
                            const std::string& value) {
  const Handle set = w.string_dataset(parent, name, value);
  w.u32_attribute(set.get(), string_checksum, crc32_of(value));
}

// Checkpoints written before the checksum have none and are read as they are.
std::string read_checked_string(hid_t parent, const char* name) {
  const Handle set(H5Dopen2(parent, name, H5P_DEFAULT), H5Dclose);
  if (set.get() < 0) throw std::runtime_error(fmt::format("no /{}", name));
  std::string value = read_string(set.get());
  if (H5Aexists(set.get(), string_checksum) > 0) {
    const Handle attr(H5Aopen(set.get(), string_checksum, H5P_DEFAULT), H5Aclose);
    std::uint32_t stored = 0;
    if (attr.get() < 0 || H5Aread(attr.get(), H5T_NATIVE_UINT32, &stored) < 0 ||
        stored != crc32_of(value))
      throw std::runtime_error(
          fmt::format("dataset {} damaged (its checksum does not match)", name));
  }
  return value;
}

std::vector<std::string> member_names(hid_t group) {
  std::vector<std::string> names;
  const H5L_iterate_t collect = [](hid_t, const char* name, const H5L_info_t*,
                                   void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names) < 0)
    throw std::runtime_error("unreadable group");
  return names;
}

}  // namespace

double Checkpoint::scalar(const std::string& name) const {
  const auto it = scalars.find(name);
  if (it == scalars.end())
    throw InputError(
        fmt::format("{}: not a complete checkpoint (no scalar {})", source.string(), name));
  return it->second;
}

const std::vector<double>& Checkpoint::array(const std::string& name) const {
  const auto it = arrays.find(name);
  if (it == arrays.end())
    throw InputError(
        fmt::format("{}: not a complete checkpoint (no array {})", source.string(), name));
  return it->second;
}

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  write_file_atomically(file, [&](hid_t h5, const fs::path& p) {
    const H5Writer w{p};
    w.string_attribute(h5, "format", format_tag);
    checked_string_dataset(w, h5, "config", checkpoint.config_toml);
    checked_string_dataset(w, h5, "source_file", checkpoint.source_file);
    const Handle arrays = w.create_group(h5, "arrays");
    // Checksums: a damaged checkpoint is refused on restart rather than continued from.
    for (const auto& [name, values] : checkpoint.arrays)
      w.vector_dataset(arrays.get(), name, values, H5T_IEEE_F64LE, true);
    const Handle scalars = w.create_group(h5, "scalars");
    for (const auto& [name, value] : checkpoint.scalars)
      w.vector_dataset(scalars.get(), name, std::span<const double>(&value, 1), H5T_IEEE_F64LE,
                       true);
  });
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  auto bad = [&](const std::string& why) {
    return InputError(fmt::format("cannot restart from '{}': {}", file.string(), why));
  };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw bad("no such checkpoint file");
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw bad("not an HDF5 file");
  const Handle h5(id, H5Fclose);
  Checkpoint cp;
  cp.source = file;
  try {
    cp.config_toml = read_checked_string(h5.get(), "config");
    cp.source_file = read_checked_string(h5.get(), "source_file");
    for (const char* group : {"arrays", "scalars"}) {
      const Handle g(H5Gopen2(h5.get(), group, H5P_DEFAULT), H5Gclose);
      if (g.get() < 0) throw std::runtime_error(fmt::format("no /{}", group));
      for (const std::string& name : member_names(g.get())) {
        const Handle set(H5Dopen2(g.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
        if (set.get() < 0) throw std::runtime_error("unreadable " + name);
        std::vector<double> values = read_vector(set.get(), name);
        if (group[0] == 'a') {
          cp.arrays[name] = std::move(values);
        } else {
          if (values.size() != 1) throw std::runtime_error("scalar " + name + " is not one value");
          cp.scalars[name] = values[0];
        }
      }
    }
  } catch (const std::runtime_error& e) {
    throw bad(e.what());
  }
  return cp;
}

}  // namespace onion
