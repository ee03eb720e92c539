#include "onion/io/run_output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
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

// Writes one HDF5 file so that a kill at any moment leaves either the previous version or the
// new one, never a torn file: the file is built under a temporary name, closed, fsync'ed and
// renamed over the final name (rename is atomic within a directory), then the directory is
// fsync'ed so the rename itself survives a crash.
template <class Fill>
void write_file_atomically(const fs::path& path, Fill&& fill) {
  const fs::path tmp = path.string() + ".tmp";
  {
    const hid_t id = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (id < 0)
      throw std::runtime_error(fmt::format("cannot create '{}': {}", tmp.string(), hdf5_reason()));
    const Handle file(id, H5Fclose);
    fill(file.get(), tmp);
  }
  auto sync = [&](const fs::path& what, int flags) {
    const int fd = ::open(what.c_str(), flags);
    if (fd < 0 || ::fsync(fd) != 0) {
      const int err = errno;
      if (fd >= 0) ::close(fd);
      throw std::runtime_error(fmt::format("cannot sync '{}': {}", what.string(), std::strerror(err)));
    }
    ::close(fd);
  };
  sync(tmp, O_RDONLY);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error(fmt::format("cannot rename '{}': {}", tmp.string(), ec.message()));
  sync(path.parent_path().empty() ? fs::path(".") : path.parent_path(), O_RDONLY | O_DIRECTORY);
}

struct HistoryColumn {
  std::string name;
  std::string units;
  std::string codes;  // non-empty for an integer code column
};

struct StoredField {
  std::string name;
  std::vector<double> data;
  std::string units;
};

}  // namespace

// The run folder: DIR/run.h5 is a small index, rewritten atomically whenever something new is
// on disk; every snapshot is its own file DIR/snapshots/NNNNNN.h5 and every flush of history
// rows its own segment DIR/history/NNNNNN.h5, each written once, atomically. The index links
// them into the layout of design.md §3: /snapshots/NNNNNN are external links to the snapshot
// files and /history/<column> are virtual datasets concatenating the segments, so a reader
// (h5py) sees one file, and a run killed at any moment leaves a readable run.h5 holding
// everything written up to its last snapshot or history flush.
struct RunOutput::Impl {
  Impl(fs::path folder, std::string config_toml, std::string version_text)
      : dir(std::move(folder)), config(std::move(config_toml)), version(std::move(version_text)),
        created(utc_now()) {}

  fs::path dir;
  std::string config;
  std::string version;
  std::string created;
  std::size_t snapshots = 0;
  std::vector<HistoryColumn> columns;
  std::vector<std::vector<double>> pending_rows;  // one vector per column
  std::vector<hsize_t> segment_rows;              // rows in each history segment on disk
  bool history_started = false;  // no more declarations once a row has been appended
  std::vector<StoredField> shells;

  [[nodiscard]] fs::path index_path() const { return dir / "run.h5"; }
  [[nodiscard]] static std::string snapshot_file(std::size_t i) {
    return "snapshots/" + snapshot_name(i) + ".h5";
  }
  [[nodiscard]] static std::string segment_file(std::size_t i) {
    return "history/" + snapshot_name(i) + ".h5";
  }

  [[noreturn]] static void fail(const fs::path& path, std::string_view what) {
    const std::string reason = hdf5_reason();
    throw std::runtime_error(
        fmt::format("{} in '{}'{}{}", what, path.string(), reason.empty() ? "" : ": ", reason));
  }
  struct Writer {  // the checks and small writers, bound to the file being written
    const fs::path& path;
    Handle check(hid_t id, Handle::Closer close, std::string_view what) const {
      if (id < 0) fail(path, what);
      return Handle(id, close);
    }
    void check(herr_t status, std::string_view what) const {
      if (status < 0) fail(path, what);
    }
    Handle create_group(hid_t parent, const std::string& name) const {
      return check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   H5Gclose, fmt::format("cannot create group {}", name));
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
    void string_attribute(hid_t object, const char* name, const std::string& value) const {
      const std::string what = fmt::format("cannot write attribute {}", name);
      const Handle type = string_type();
      const Handle space = scalar_space();
      const Handle attr = check(
          H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose, what);
      const char* text = value.c_str();
      check(H5Awrite(attr.get(), type.get(), &text), what);
    }
    void double_attribute(hid_t object, const char* name, double value) const {
      const std::string what = fmt::format("cannot write attribute {}", name);
      const Handle space = scalar_space();
      const Handle attr = check(
          H5Acreate2(object, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
          what);
      check(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value), what);
    }
    void string_dataset(hid_t parent, const char* name, const std::string& value) const {
      const std::string what = fmt::format("cannot write dataset {}", name);
      const Handle type = string_type();
      const Handle space = scalar_space();
      const Handle set = check(
          H5Dcreate2(parent, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
          H5Dclose, what);
      const char* text = value.c_str();
      check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &text), what);
    }
    // A 1-D dataset of `values` stored as `file_type` (HDF5 converts from double).
    Handle vector_dataset(hid_t parent, const std::string& name, std::span<const double> values,
                          hid_t file_type) const {
      const std::string what = fmt::format("cannot write dataset {}", name);
      const hsize_t n = values.size();
      const Handle space = check(H5Screate_simple(1, &n, nullptr), H5Sclose, what);
      Handle set = check(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                    H5P_DEFAULT, H5P_DEFAULT),
                         H5Dclose, what);
      // An empty span may have no storage, and H5Dwrite rejects a null buffer.
      if (n > 0)
        check(H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
              what);
      return set;
    }
    void field(hid_t parent, const std::string& name, std::span<const double> data,
               const std::string& units) const {
      const Handle set = vector_dataset(parent, name, data, H5T_IEEE_F64LE);
      string_attribute(set.get(), "units", units);
    }
  };

  [[nodiscard]] hid_t column_type(const HistoryColumn& c) const {
    return c.codes.empty() ? H5T_IEEE_F64LE : H5T_STD_I32LE;
  }

  void write_segment() {
    if (columns.empty() || pending_rows.front().empty()) return;
    write_file_atomically(dir / segment_file(segment_rows.size()), [&](hid_t file, const fs::path& p) {
      const Writer w{p};
      for (std::size_t c = 0; c < columns.size(); ++c)
        w.vector_dataset(file, columns[c].name, pending_rows[c], column_type(columns[c]));
    });
    segment_rows.push_back(pending_rows.front().size());
    for (auto& column : pending_rows) column.clear();
  }

  // /history/<name>: a virtual dataset over the column's data in every segment.
  void write_history_column(const Writer& w, hid_t history, const HistoryColumn& c) const {
    const std::string what = fmt::format("cannot write /history/{}", c.name);
    hsize_t total = 0;
    for (const hsize_t rows : segment_rows) total += rows;
    const Handle space = w.check(H5Screate_simple(1, &total, nullptr), H5Sclose, what);
    const Handle props = w.check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, what);
    hsize_t offset = 0;
    for (std::size_t k = 0; k < segment_rows.size(); ++k) {
      const hsize_t rows = segment_rows[k];
      const Handle source = w.check(H5Screate_simple(1, &rows, nullptr), H5Sclose, what);
      const Handle target = w.check(H5Scopy(space.get()), H5Sclose, what);
      w.check(H5Sselect_hyperslab(target.get(), H5S_SELECT_SET, &offset, nullptr, &rows, nullptr),
              what);
      w.check(H5Pset_virtual(props.get(), target.get(), segment_file(k).c_str(), c.name.c_str(),
                             source.get()),
              what);
      offset += rows;
    }
    const Handle set = w.check(H5Dcreate2(history, c.name.c_str(), column_type(c), space.get(),
                                          H5P_DEFAULT, props.get(), H5P_DEFAULT),
                               H5Dclose, what);
    w.string_attribute(set.get(), "units", c.codes.empty() ? c.units : "code, see attribute codes");
    if (!c.codes.empty()) w.string_attribute(set.get(), "codes", c.codes);
  }

  void write_index() const {
    write_file_atomically(index_path(), [&](hid_t file, const fs::path& p) {
      const Writer w{p};
      w.string_attribute(file, "onion_version", version);
      w.string_attribute(file, "created", created);
      w.string_attribute(file, "layout",
                         "index: /snapshots/* are external links to snapshots/*.h5, /history/* "
                         "virtual datasets over history/*.h5");
      w.string_dataset(file, "config", config);
      const Handle snaps = w.create_group(file, "snapshots");
      for (std::size_t i = 0; i < snapshots; ++i)
        w.check(H5Lcreate_external(snapshot_file(i).c_str(), "/", snaps.get(),
                                   snapshot_name(i).c_str(), H5P_DEFAULT, H5P_DEFAULT),
                "cannot link a snapshot");
      const Handle history = w.create_group(file, "history");
      for (const HistoryColumn& c : columns) write_history_column(w, history.get(), c);
      const Handle shell_group = w.create_group(file, "shells");
      for (const StoredField& f : shells) w.field(shell_group.get(), f.name, f.data, f.units);
    });
  }
};

RunOutput::RunOutput(const fs::path& dir, const std::string& config_toml, std::string version) {
  std::error_code ec;
  for (const char* sub : {"snapshots", "history"}) {
    fs::create_directories(dir / sub, ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("cannot create output directory '{}': {}", dir.string(), ec.message()));
    // A new run owns its folder: parts of an earlier run there would be linked to nothing but
    // could be mistaken for this run's.
    for (const auto& entry : fs::directory_iterator(dir / sub))
      if (entry.path().extension() == ".h5" || entry.path().extension() == ".tmp")
        fs::remove(entry.path(), ec);
  }
  // Failures become exceptions carrying HDF5's own reason; the library's stack dump on stderr
  // would only repeat it.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  impl_ = std::make_unique<Impl>(dir, config_toml, std::move(version));
  impl_->write_index();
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
  write_file_atomically(impl_->dir / Impl::snapshot_file(impl_->snapshots),
                        [&](hid_t file, const fs::path& p) {
                          const Impl::Writer w{p};
                          w.double_attribute(file, "t", t);
                          if (z) w.double_attribute(file, "z", *z);
                          for (const auto& [group_name, fields] : groups) {
                            const Handle group = w.create_group(file, group_name);
                            for (const Field& f : fields) w.field(group.get(), f.name, f.data, f.units);
                          }
                        });
  ++impl_->snapshots;
  // The history up to this snapshot goes to disk with it, so a killed run keeps both.
  impl_->write_segment();
  impl_->write_index();
}

void RunOutput::declare_history(const std::vector<std::pair<std::string, std::string>>& columns) {
  for (const auto& [name, units] : columns) declare_column(name, units, "");
}

void RunOutput::declare_history_code(const std::string& name,
                                     const std::vector<std::string>& labels) {
  declare_column(name, "", code_labels(labels));
}

void RunOutput::declare_column(const std::string& name, const std::string& units,
                               const std::string& codes) {
  if (impl_->history_started)
    throw std::logic_error(fmt::format("history column {} declared after the first row", name));
  impl_->columns.push_back({name, units, codes});
  impl_->pending_rows.emplace_back();
}

void RunOutput::append_history(std::span<const double> row) {
  if (row.size() != impl_->columns.size())
    throw std::invalid_argument(fmt::format("history row has {} values for {} columns", row.size(),
                                            impl_->columns.size()));
  impl_->history_started = true;
  for (std::size_t c = 0; c < row.size(); ++c) impl_->pending_rows[c].push_back(row[c]);
}

void RunOutput::flush_history() {
  if (impl_->columns.empty() || impl_->pending_rows.front().empty()) return;
  impl_->write_segment();
  impl_->write_index();
}

void RunOutput::write_shells(const std::vector<Field>& fields) {
  for (const Field& f : fields) {
    auto same = [&](const StoredField& s) { return s.name == f.name; };
    std::erase_if(impl_->shells, same);
    impl_->shells.push_back({f.name, std::vector<double>(f.data.begin(), f.data.end()), f.units});
  }
  impl_->write_index();
}

std::size_t RunOutput::snapshots_written() const {
  return impl_->snapshots;
}

fs::path RunOutput::file() const {
  return impl_->index_path();
}

}  // namespace onion
