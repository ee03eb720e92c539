#include "onion/io/run_output.hpp"

#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <hdf5.h>

namespace onion {
namespace {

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
std::string hdf5_reason() {
  std::string reason;
  const H5E_walk2_t take_innermost = [](unsigned n, const H5E_error2_t* err, void* out) -> herr_t {
    if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(out) = err->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_innermost, &reason);
  return reason;
}

std::string snapshot_name(std::size_t index) {
  return fmt::format("{:06d}", index);
}

std::string code_labels(const std::vector<std::string>& labels) {
  std::string text;
  for (std::size_t i = 0; i < labels.size(); ++i)
    text += fmt::format("{}{}:{}", i == 0 ? "" : " ", i, labels[i]);
  return text;
}

std::string utc_now() {
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", fmt::gmtime(std::time(nullptr)));
}

constexpr hsize_t history_chunk = 1024;

}  // namespace

struct RunOutput::Impl {
  explicit Impl(fs::path file_path)
      : path(std::move(file_path)),
        file(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                   "cannot create the file")) {}

  fs::path path;
  Handle file;
  std::size_t snapshots = 0;
  std::vector<std::string> history_columns;
  std::vector<std::vector<double>> pending_rows;  // one vector per column
  hsize_t history_rows_on_disk = 0;
  bool history_started = false;  // no more declarations once a row has been appended

  [[noreturn]] void fail(std::string_view what) const {
    const std::string reason = hdf5_reason();
    throw std::runtime_error(
        fmt::format("{} in '{}'{}{}", what, path.string(), reason.empty() ? "" : ": ", reason));
  }
  Handle check(hid_t id, Handle::Closer close, std::string_view what) const {
    if (id < 0) fail(what);
    return Handle(id, close);
  }
  void check(herr_t status, std::string_view what) const {
    if (status < 0) fail(what);
  }

  Handle open_group(hid_t parent, const std::string& name) const {
    return check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose,
                 fmt::format("cannot open group {}", name));
  }
  Handle create_group(hid_t parent, const std::string& name) const {
    return check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                 fmt::format("cannot create group {}", name));
  }

  Handle string_type() const {
    Handle type = check(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create the string type");
    check(H5Tset_size(type.get(), H5T_VARIABLE), "cannot create the string type");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot create the string type");
    return type;
  }
  Handle scalar_space() const {
    return check(H5Screate(H5S_SCALAR), H5Sclose, "cannot create a dataspace");
  }

  void write_string_attribute(hid_t object, const char* name, const std::string& value) const {
    const std::string what = fmt::format("cannot write attribute {}", name);
    const Handle type = string_type();
    const Handle space = scalar_space();
    const Handle attr =
        check(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              what);
    const char* text = value.c_str();
    check(H5Awrite(attr.get(), type.get(), &text), what);
  }

  void write_double_attribute(hid_t object, const char* name, double value) const {
    const std::string what = fmt::format("cannot write attribute {}", name);
    const Handle space = scalar_space();
    const Handle attr =
        check(H5Acreate2(object, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, what);
    check(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value), what);
  }

  void write_string_dataset(hid_t parent, const char* name, const std::string& value) const {
    const std::string what = fmt::format("cannot write dataset {}", name);
    const Handle type = string_type();
    const Handle space = scalar_space();
    const Handle set = check(
        H5Dcreate2(parent, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose, what);
    const char* text = value.c_str();
    check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text), what);
  }

  void write_field(hid_t parent, const Field& field) const {
    const std::string what = fmt::format("cannot write dataset {}", field.name);
    const hsize_t n = field.data.size();
    const Handle space = check(H5Screate_simple(1, &n, nullptr), H5Sclose, what);
    const Handle set = check(H5Dcreate2(parent, field.name.c_str(), H5T_IEEE_F64LE, space.get(),
                                        H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                             H5Dclose, what);
    // An empty span may have no storage, and H5Dwrite rejects a null buffer.
    if (n > 0)
      check(
          H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, field.data.data()),
          what);
    write_string_attribute(set.get(), "units", field.units);
  }

  // Creates the empty, extendible /history/<name> and returns it for its attributes.
  Handle create_history_column(const std::string& name, hid_t file_type, const std::string& units) {
    if (history_started)
      throw std::logic_error(fmt::format("history column {} declared after the first row", name));
    const std::string what = fmt::format("cannot create dataset /history/{}", name);
    const hsize_t empty = 0;
    const hsize_t unlimited = H5S_UNLIMITED;
    const Handle space = check(H5Screate_simple(1, &empty, &unlimited), H5Sclose, what);
    const Handle props = check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, what);
    check(H5Pset_chunk(props.get(), 1, &history_chunk), what);
    const Handle history = open_group(file.get(), "/history");
    Handle set = check(H5Dcreate2(history.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                  props.get(), H5P_DEFAULT),
                       H5Dclose, what);
    write_string_attribute(set.get(), "units", units);
    history_columns.push_back(name);
    pending_rows.emplace_back();
    return set;
  }

  void append_to_history_column(hid_t history, std::size_t column) const {
    const std::string& name = history_columns[column];
    const std::vector<double>& values = pending_rows[column];
    const std::string what = fmt::format("cannot append to /history/{}", name);
    const Handle set = check(H5Dopen2(history, name.c_str(), H5P_DEFAULT), H5Dclose, what);
    const hsize_t start = history_rows_on_disk;
    const hsize_t count = values.size();
    const hsize_t size = start + count;
    check(H5Dset_extent(set.get(), &size), what);
    const Handle file_space = check(H5Dget_space(set.get()), H5Sclose, what);
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr),
          what);
    const Handle memory_space = check(H5Screate_simple(1, &count, nullptr), H5Sclose, what);
    // Code columns are int32 on disk: HDF5 converts the doubles while writing.
    check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT,
                   values.data()),
          what);
  }

  void flush_file() const { check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "cannot flush"); }
};

RunOutput::RunOutput(const fs::path& dir, const std::string& config_toml, std::string version) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("cannot create output directory '{}': {}", dir.string(), ec.message()));
  // Failures become exceptions carrying HDF5's own reason; the library's stack dump on stderr
  // would only repeat it.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  impl_ = std::make_unique<Impl>(dir / "run.h5");
  const hid_t root = impl_->file.get();
  impl_->write_string_attribute(root, "onion_version", version);
  impl_->write_string_attribute(root, "created", utc_now());
  impl_->write_string_dataset(root, "config", config_toml);
  for (const char* group : {"snapshots", "history", "shells"}) impl_->create_group(root, group);
  impl_->flush_file();
}

RunOutput::RunOutput(RunOutput&&) noexcept = default;
RunOutput& RunOutput::operator=(RunOutput&&) noexcept = default;

RunOutput::~RunOutput() {
  if (!impl_) return;
  try {
    flush_history();
  } catch (const std::exception& e) {
    fmt::print(stderr, "onion: warning: history rows lost: {}\n", e.what());
  }
}

void RunOutput::write_snapshot(double t, std::optional<double> z,
                               const std::vector<FieldGroup>& groups) {
  const Handle snapshots = impl_->open_group(impl_->file.get(), "/snapshots");
  const Handle snapshot = impl_->create_group(snapshots.get(), snapshot_name(impl_->snapshots));
  impl_->write_double_attribute(snapshot.get(), "t", t);
  if (z) impl_->write_double_attribute(snapshot.get(), "z", *z);
  for (const auto& [group_name, fields] : groups) {
    const Handle group = impl_->create_group(snapshot.get(), group_name);
    for (const Field& field : fields) impl_->write_field(group.get(), field);
  }
  ++impl_->snapshots;
  impl_->flush_file();
}

void RunOutput::declare_history(const std::vector<std::pair<std::string, std::string>>& columns) {
  for (const auto& [name, units] : columns)
    impl_->create_history_column(name, H5T_IEEE_F64LE, units);
}

void RunOutput::declare_history_code(const std::string& name,
                                     const std::vector<std::string>& labels) {
  const Handle set = impl_->create_history_column(name, H5T_STD_I32LE, "code, see attribute codes");
  impl_->write_string_attribute(set.get(), "codes", code_labels(labels));
}

void RunOutput::append_history(std::span<const double> row) {
  if (row.size() != impl_->history_columns.size())
    throw std::invalid_argument(fmt::format("history row has {} values for {} columns", row.size(),
                                            impl_->history_columns.size()));
  impl_->history_started = true;
  for (std::size_t c = 0; c < row.size(); ++c) impl_->pending_rows[c].push_back(row[c]);
}

void RunOutput::flush_history() {
  if (impl_->history_columns.empty() || impl_->pending_rows.front().empty()) return;
  const Handle history = impl_->open_group(impl_->file.get(), "/history");
  for (std::size_t c = 0; c < impl_->history_columns.size(); ++c)
    impl_->append_to_history_column(history.get(), c);
  impl_->history_rows_on_disk += impl_->pending_rows.front().size();
  for (auto& column : impl_->pending_rows) column.clear();
  impl_->flush_file();
}

void RunOutput::write_shells(const std::vector<Field>& fields) {
  const Handle shells = impl_->open_group(impl_->file.get(), "/shells");
  for (const Field& field : fields) {
    const htri_t exists = H5Lexists(shells.get(), field.name.c_str(), H5P_DEFAULT);
    impl_->check(exists, fmt::format("cannot look up /shells/{}", field.name));
    if (exists > 0)
      impl_->check(H5Ldelete(shells.get(), field.name.c_str(), H5P_DEFAULT),
                   fmt::format("cannot replace /shells/{}", field.name));
    impl_->write_field(shells.get(), field);
  }
  impl_->flush_file();
}

std::size_t RunOutput::snapshots_written() const {
  return impl_->snapshots;
}

const fs::path& RunOutput::file() const {
  return impl_->path;
}

}  // namespace onion
