#pragma once
// HDF5 plumbing shared by the output files of onion (run folder, checkpoints): RAII handles,
// HDF5's own error reason, atomic whole-file writes and small typed writers.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "onion/core/units.hpp"

namespace onion::io_detail {

namespace fs = std::filesystem;

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  [[nodiscard]] hid_t get() const { return id_; }

 private:
  hid_t id_;
  Closer close_;
};

// The innermost entry of the HDF5 error stack is the most specific one (it carries the errno
// text when a file cannot be created, for instance).
inline std::string hdf5_reason() {
  std::string reason;
  const H5E_walk2_t take_innermost = [](unsigned n, const H5E_error2_t* err, void* out) -> herr_t {
    if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(out) = err->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_innermost, &reason);
  std::replace(reason.begin(), reason.end(), '\n', ' ');  // a file driver's text has newlines
  return reason;
}

// Whether a write reaches the disk before it returns (fsync of the file and its directory)
// or only the page cache, which a killed process cannot lose but a power cut can.
enum class Sync { now, later };

inline void sync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(
        fmt::format("cannot sync '{}': {}", path.string(), std::strerror(err)));
  }
  ::close(fd);
}

inline void sync_directory_of(const fs::path& path) {
  sync_path(path.parent_path().empty() ? fs::path(".") : path.parent_path(),
            O_RDONLY | O_DIRECTORY);
}

// Files written with Sync::later, synced now (with their directories).
inline void sync_files(const std::vector<fs::path>& files) {
  for (const fs::path& file : files) sync_path(file, O_RDONLY);
  for (std::size_t i = 0; i < files.size(); ++i)
    if (i == 0 || files[i].parent_path() != files[i - 1].parent_path()) sync_directory_of(files[i]);
}

// Writes `image` to `path` (and syncs it if `sync` is Sync::now); on any failure removes it
// and throws, naming it.
inline void write_bytes(const fs::path& path, std::span<const char> image, Sync sync) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  int error = fd < 0 ? errno : 0;
  for (std::size_t done = 0; error == 0 && done < image.size();) {
    const ssize_t n = ::write(fd, image.data() + done, image.size() - done);
    if (n < 0 && errno != EINTR) error = errno;
    if (n > 0) done += static_cast<std::size_t>(n);
  }
  if (error == 0 && sync == Sync::now && ::fsync(fd) != 0) error = errno;
  if (fd >= 0 && ::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(path.c_str());
    throw std::runtime_error(
        fmt::format("cannot write '{}': {}", path.string(), std::strerror(error)));
  }
}

// The bytes of an HDF5 file: `size` of them in `data`.
struct FileImage {
  std::unique_ptr<char[]> data;
  std::size_t size = 0;
  [[nodiscard]] std::span<const char> bytes() const { return {data.get(), size}; }
};

// The bytes of an HDF5 file that `fill` builds in memory (the core driver, no backing
// store): HDF5 itself never writes to disk, so a full disk cannot fail it halfway, when it
// leaves a file open that it later crashes closing at exit. The driver grows its memory by
// `expected` bytes at a time (rounded up to 64 KiB): at least the file's size, one
// allocation; every growth copies what is there and zeroes the rest.
template <class Fill>
FileImage file_image(const fs::path& name, Fill&& fill, std::size_t expected = 0) {
  auto fail_with = [&](std::string_view what) {
    throw std::runtime_error(fmt::format("cannot {} '{}': {}", what, name.string(), hdf5_reason()));
  };
  constexpr std::size_t block = std::size_t{1} << 16;
  const std::size_t increment =
      std::max<std::size_t>(block, (expected + block - 1) / block * block);
  const Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (access.get() < 0 || H5Pset_fapl_core(access.get(), increment, false) < 0) fail_with("create");
  const hid_t id = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get());
  if (id < 0) fail_with("create");
  FileImage image;
  {
    const Handle file(id, H5Fclose);
    fill(file.get(), name);
    if (H5Fflush(id, H5F_SCOPE_LOCAL) < 0) fail_with("write");
    const ssize_t size = H5Fget_file_image(id, nullptr, 0);
    if (size < 0) fail_with("write");
    image.size = static_cast<std::size_t>(size);
    image.data = std::make_unique_for_overwrite<char[]>(image.size);
    if (H5Fget_file_image(id, image.data.get(), image.size) != size) fail_with("write");
  }
  return image;
}

// Writes one HDF5 file so that a kill, or a full disk, at any moment leaves either the
// previous version or the new one, never a torn file: the file is built in memory, written
// under a temporary name, every call checked, then renamed over the final name (rename is
// atomic within a directory). With Sync::now the file is fsync'ed before the rename and the
// directory after it, so that the new version also survives a power cut. `expected`: the
// file's size, roughly, if known (file_image).
template <class Fill>
void write_file_atomically(const fs::path& path, Fill&& fill, Sync sync = Sync::now,
                           std::size_t expected = 0) {
  const fs::path tmp = path.string() + ".tmp";
  write_bytes(tmp, file_image(tmp, std::forward<Fill>(fill), expected).bytes(), sync);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot rename '{}': {}", tmp.string(), ec.message()));
  }
  if (sync == Sync::now) sync_directory_of(path);
}

[[noreturn]] inline void fail(const fs::path& path, std::string_view what) {
  const std::string reason = hdf5_reason();
  throw std::runtime_error(
      fmt::format("{} in '{}'{}{}", what, path.string(), reason.empty() ? "" : ": ", reason));
}
// The checks and small writers of one file being written; failures name the file. The
// string type, the scalar dataspace and the property lists are made once per writer; objects
// are created without HDF5's access and modification times (one header message fewer, and
// files that differ only in when they were written are the same bytes).
struct H5Writer {
  explicit H5Writer(const fs::path& file)
      : path(file),
        text(check(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create the string type")),
        scalar(check(H5Screate(H5S_SCALAR), H5Sclose, "cannot create a dataspace")),
        group_props(check(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "cannot create a group")),
        dataset_props(check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "cannot create a dataset")) {
    check(H5Tset_size(text.get(), H5T_VARIABLE), "cannot create the string type");
    check(H5Tset_cset(text.get(), H5T_CSET_UTF8), "cannot create the string type");
    check(H5Pset_obj_track_times(group_props.get(), false), "cannot create a group");
    check(H5Pset_obj_track_times(dataset_props.get(), false), "cannot create a dataset");
  }
  const fs::path& path;

  Handle check(hid_t id, Handle::Closer close, std::string_view what) const {
    if (id < 0) fail(path, what);
    return Handle(id, close);
  }
  void check(herr_t status, std::string_view what) const {
    if (status < 0) fail(path, what);
  }
  Handle create_group(hid_t parent, const std::string& name) const {
    return check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, group_props.get(), H5P_DEFAULT),
                 H5Gclose, fmt::format("cannot create group {}", name));
  }
  // The variable-length UTF-8 string type of every string written.
  [[nodiscard]] hid_t string_type() const { return text.get(); }
  [[nodiscard]] hid_t scalar_space() const { return scalar.get(); }
  void string_attribute(hid_t object, const char* name, const std::string& value) const {
    const Handle attr(H5Acreate2(object, name, text.get(), scalar.get(), H5P_DEFAULT, H5P_DEFAULT),
                      H5Aclose);
    const char* chars = value.c_str();
    if (attr.get() < 0 || H5Awrite(attr.get(), text.get(), &chars) < 0)
      fail(path, fmt::format("cannot write attribute {}", name));
  }
  void double_attribute(hid_t object, const char* name, double value) const {
    const Handle attr(
        H5Acreate2(object, name, H5T_IEEE_F64LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (attr.get() < 0 || H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0)
      fail(path, fmt::format("cannot write attribute {}", name));
  }
  void u32_attribute(hid_t object, const char* name, std::uint32_t value) const {
    const Handle attr(
        H5Acreate2(object, name, H5T_STD_U32LE, scalar.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (attr.get() < 0 || H5Awrite(attr.get(), H5T_NATIVE_UINT32, &value) < 0)
      fail(path, fmt::format("cannot write attribute {}", name));
  }
  Handle string_dataset(hid_t parent, const char* name, const std::string& value) const {
    const std::string what = fmt::format("cannot write dataset {}", name);
    Handle set = check(H5Dcreate2(parent, name, text.get(), scalar.get(), H5P_DEFAULT,
                                  dataset_props.get(), H5P_DEFAULT),
                       H5Dclose, what);
    const char* chars = value.c_str();
    check(H5Dwrite(set.get(), text.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &chars), what);
    return set;
  }
  // A 1-D dataset of `values` stored as `file_type` (HDF5 converts from double). With
  // `checksum`, a non-empty one carries HDF5's Fletcher32 checksum, which every read verifies
  // (the filter needs chunks: of at most 2^16 values).
  Handle vector_dataset(hid_t parent, const std::string& name, std::span<const double> values,
                        hid_t file_type, bool checksum = false) const {
    const std::string what = fmt::format("cannot write dataset {}", name);
    const hsize_t n = values.size();
    const Handle space = check(H5Screate_simple(1, &n, nullptr), H5Sclose, what);
    std::optional<Handle> chunked;
    if (checksum && n > 0) {
      chunked.emplace(check(H5Pcopy(dataset_props.get()), H5Pclose, what));
      const hsize_t chunk = std::min<hsize_t>(n, hsize_t{1} << 16);
      check(H5Pset_chunk(chunked->get(), 1, &chunk), what);
      check(H5Pset_fletcher32(chunked->get()), what);
    }
    Handle set = check(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                  chunked ? chunked->get() : dataset_props.get(), H5P_DEFAULT),
                       H5Dclose, what);
    // An empty span may have no storage, and H5Dwrite rejects a null buffer.
    if (n > 0)
      check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
            what);
    return set;
  }
  // A dataset of `type` and `space` holding `bytes` as stored (of that type).
  Handle raw_dataset(hid_t parent, const char* name, hid_t type, hid_t space,
                     std::span<const char> bytes) const {
    const std::string what = fmt::format("cannot write dataset {}", name);
    Handle set =
        check(H5Dcreate2(parent, name, type, space, H5P_DEFAULT, dataset_props.get(), H5P_DEFAULT),
              H5Dclose, what);
    if (!bytes.empty())
      check(H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()), what);
    return set;
  }
  void field(hid_t parent, const std::string& name, std::span<const double> data,
             const UnitOf& unit) const {
    const Handle set = vector_dataset(parent, name, data, H5T_IEEE_F64LE);
    unit_attributes(set.get(), unit);
  }
  // core/units.hpp, UnitOf.
  void unit_attributes(hid_t object, const UnitOf& unit) const {
    string_attribute(object, "units", unit.label);
    string_attribute(object, "unit", unit.unit);
    double_attribute(object, "to_cgs", unit.to_cgs);
  }

 private:
  Handle text;
  Handle scalar;
  Handle group_props;
  Handle dataset_props;
};

}  // namespace onion::io_detail
