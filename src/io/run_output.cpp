#include "onion/io/run_output.hpp"

#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cctype>

#include "hdf5_file.hpp"
#include "onion/core/error.hpp"

namespace onion {
namespace {

namespace fs = std::filesystem;
using namespace io_detail;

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
      : dir(std::move(folder)),
        config(std::move(config_toml)),
        version(std::move(version_text)),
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
  bool failed = false;           // a write failed: the destructor does not try again
  std::vector<StoredField> shells;

  [[nodiscard]] fs::path index_path() const { return dir / "run.h5"; }
  [[nodiscard]] static std::string snapshot_file(std::size_t i) {
    return "snapshots/" + snapshot_name(i) + ".h5";
  }
  [[nodiscard]] static std::string segment_file(std::size_t i) {
    return "history/" + snapshot_name(i) + ".h5";
  }

  [[nodiscard]] hid_t column_type(const HistoryColumn& c) const {
    return c.codes.empty() ? H5T_IEEE_F64LE : H5T_STD_I32LE;
  }

  // Runs `write`, remembering a failure.
  template <class Write>
  void guarded(Write&& write) {
    try {
      write();
    } catch (...) {
      failed = true;
      throw;
    }
  }

  void write_segment() {
    if (columns.empty() || pending_rows.front().empty()) return;
    guarded([&] { write_segment_file(); });
    segment_rows.push_back(pending_rows.front().size());
    for (auto& column : pending_rows) column.clear();
  }

  void write_segment_file() const {
    write_file_atomically(
        dir / segment_file(segment_rows.size()), [&](hid_t file, const fs::path& p) {
          const H5Writer w{p};
          for (std::size_t c = 0; c < columns.size(); ++c)
            w.vector_dataset(file, columns[c].name, pending_rows[c], column_type(columns[c]));
        });
  }

  // /history/<name>: a virtual dataset over the column's data in every segment.
  void write_history_column(const H5Writer& w, hid_t history, const HistoryColumn& c) const {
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

  void write_index() {
    guarded([&] { write_index_file(); });
  }

  void write_index_file() const {
    write_file_atomically(index_path(), [&](hid_t file, const fs::path& p) {
      const H5Writer w{p};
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
  // After a failed write the run has reported it; a second attempt would only repeat it.
  if (!impl_ || impl_->failed) return;
  try {
    flush_history();
  } catch (const std::exception& e) {
    fmt::print(stderr, "onion: warning: history rows lost: {}\n", e.what());
  }
}

void RunOutput::write_snapshot(double t, std::optional<double> z,
                               const std::vector<FieldGroup>& groups) {
  impl_->guarded([&] { write_snapshot_file(t, z, groups); });
  ++impl_->snapshots;
  // The history up to this snapshot goes to disk with it, so a killed run keeps both.
  impl_->write_segment();
  impl_->write_index();
}

void RunOutput::write_snapshot_file(double t, std::optional<double> z,
                                    const std::vector<FieldGroup>& groups) const {
  write_file_atomically(impl_->dir / Impl::snapshot_file(impl_->snapshots),
                        [&](hid_t file, const fs::path& p) {
                          const H5Writer w{p};
                          w.double_attribute(file, "t", t);
                          if (z) w.double_attribute(file, "z", *z);
                          for (const auto& [group_name, fields] : groups) {
                            const Handle group = w.create_group(file, group_name);
                            for (const Field& f : fields)
                              w.field(group.get(), f.name, f.data, f.units);
                          }
                        });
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
  // A resumed output already has segments on disk: the index shows the column at once.
  if (!impl_->segment_rows.empty()) impl_->write_index();
}

void RunOutput::append_history(std::span<const double> row) {
  if (row.size() != impl_->columns.size())
    throw std::invalid_argument(
        fmt::format("history row has {} values for {} columns", row.size(), impl_->columns.size()));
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

RunOutput::Position RunOutput::checkpoint_position() {
  impl_->write_segment();
  impl_->write_index();
  Position at;
  at.snapshots = impl_->snapshots;
  at.segment_rows.assign(impl_->segment_rows.begin(), impl_->segment_rows.end());
  return at;
}

RunOutput RunOutput::resume(const fs::path& dir, const std::string& config_toml,
                            std::string version, const Position& position) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  RunOutput out;
  out.impl_ = std::make_unique<Impl>(dir, config_toml, std::move(version));
  Impl& impl = *out.impl_;
  impl.snapshots = position.snapshots;
  for (const double rows : position.segment_rows)
    impl.segment_rows.push_back(static_cast<hsize_t>(rows));
  // A kept part the restart would link to must be whole: HDF5 refuses to open a truncated
  // file (its superblock records the end).
  auto require = [&](const std::string& part) {
    if (!fs::exists(dir / part))
      throw InputError(fmt::format("cannot restart in '{}': {} is missing", dir.string(), part));
    const hid_t file = H5Fopen((dir / part).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0)
      throw InputError(fmt::format("cannot restart in '{}': {} is damaged ({})", dir.string(), part,
                                   hdf5_reason()));
    H5Fclose(file);
  };
  for (std::size_t i = 0; i < impl.snapshots; ++i) require(Impl::snapshot_file(i));
  for (std::size_t k = 0; k < impl.segment_rows.size(); ++k) require(Impl::segment_file(k));
  // What the killed run wrote after its checkpoint is written again by the restarted run.
  auto remove_from = [&](const char* sub, std::size_t keep) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir / sub)) {
      const std::string stem = entry.path().stem().string();
      const bool numbered = entry.path().extension() == ".h5" && !stem.empty() &&
                            std::all_of(stem.begin(), stem.end(), ::isdigit);
      if (entry.path().extension() == ".tmp" || (numbered && std::stoul(stem) >= keep))
        fs::remove(entry.path(), ec);
    }
  };
  remove_from("snapshots", impl.snapshots);
  remove_from("history", impl.segment_rows.size());
  impl.write_index();
  return out;
}

std::size_t RunOutput::snapshots_written() const {
  return impl_->snapshots;
}

fs::path RunOutput::file() const {
  return impl_->index_path();
}

}  // namespace onion
