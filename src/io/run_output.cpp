#include "onion/io/run_output.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cctype>

#include "hdf5_file.hpp"
#include "onion/core/build_info.hpp"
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
  UnitOf unit;
  std::string codes;         // non-empty for an integer code column
  std::vector<double> rows;  // every row so far
};

struct StoredField {
  std::string name;
  std::vector<double> data;
  UnitOf unit;
};

// Where one snapshot's group lives: a part file and the path of the group in it.
struct SnapshotSource {
  std::string file;  // relative to the run folder
  std::string path;
};

// Snapshot `t`, `z`, groups of fields, at `h5` (the root of a part or /snapshots/NNNNNN).
void write_snapshot_group(const H5Writer& w, hid_t h5, double t, std::optional<double> z,
                          const std::vector<FieldGroup>& groups) {
  w.double_attribute(h5, "t", t);
  if (z) w.double_attribute(h5, "z", *z);
  for (const auto& [group_name, fields] : groups) {
    const Handle group = w.create_group(h5, group_name);
    for (const Field& f : fields) w.field(group.get(), f.name, f.data, f.unit);
  }
}

using Clock = std::chrono::steady_clock;

// The target of the external link `name` in `group`, or nullopt for a group stored in place.
std::optional<SnapshotSource> external_target(hid_t group, const char* name) {
  H5L_info_t info;
  if (H5Lget_info(group, name, &info, H5P_DEFAULT) < 0 || info.type != H5L_TYPE_EXTERNAL)
    return std::nullopt;
  std::vector<char> buffer(info.u.val_size);
  const char* file = nullptr;
  const char* path = nullptr;
  unsigned flags = 0;
  if (H5Lget_val(group, name, buffer.data(), buffer.size(), H5P_DEFAULT) < 0 ||
      H5Lunpack_elink_val(buffer.data(), buffer.size(), &flags, &file, &path) < 0)
    return std::nullopt;
  return SnapshotSource{file, path};
}

std::string attribute_text(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return {};
  const Handle attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  const Handle type(H5Aget_type(attr.get()), H5Tclose);
  char* text = nullptr;
  if (attr.get() < 0 || H5Aread(attr.get(), type.get(), &text) < 0 || text == nullptr) return {};
  std::string value(text);
  H5free_memory(text);
  return value;
}

}  // namespace

// The run folder. While a run goes on, DIR/run.h5 is an index: the config, the history and
// the shells in place, and /snapshots/NNNNNN external links to one file per snapshot
// (DIR/snapshots/NNNNNN.h5, written once). Every file is written whole under a temporary
// name and renamed into place, so a run killed at any moment leaves a readable run.h5. The
// index is rewritten only when that costs under 1% of the time since its last rewrite (or
// the snapshots have doubled since, or one is asked for: a checkpoint, the end): it grows
// with the run, and rewriting it at every snapshot made output quadratic in the run's length.
// When the run ends, finish() replaces the index with one self-contained run.h5 and removes
// the parts.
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
  std::vector<SnapshotSource> snapshots;
  std::vector<HistoryColumn> columns;
  std::size_t declared = 0;  // columns declared by this run, the first ones in `columns`
  std::size_t history_rows = 0;
  bool history_started = false;  // no more declarations once a row has been appended
  bool failed = false;           // a write failed: the destructor does not try again
  bool finished = false;         // run.h5 is self-contained and the parts are gone
  std::vector<StoredField> shells;
  std::vector<fs::path> unsynced;  // snapshot files not yet fsync'ed (see checkpoint_position)
  std::size_t snapshots_indexed = 0;
  Clock::time_point index_written{};
  Clock::duration index_cost{};

  static constexpr double index_share = 0.01;  // of wall time, at most, spent on the index

  [[nodiscard]] fs::path index_path() const { return dir / "run.h5"; }
  [[nodiscard]] static std::string snapshot_file(std::size_t i) {
    return "snapshots/" + snapshot_name(i) + ".h5";
  }

  [[nodiscard]] static hid_t column_type(const HistoryColumn& c) {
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

  [[nodiscard]] bool index_due() const {
    const auto since = Clock::now() - index_written;
    return snapshots.size() >= 2 * snapshots_indexed ||
           std::chrono::duration<double>(since).count() * index_share >=
               std::chrono::duration<double>(index_cost).count();
  }

  void write_index(Sync sync = Sync::later) {
    const auto start = Clock::now();
    guarded([&] {
      write_file_atomically(
          index_path(),
          [&](hid_t file, const fs::path& p) {
            const H5Writer w{p};
            write_common(w, file,
                         "index of a run in progress or killed: /snapshots/* are external links to "
                         "files under snapshots/; copy the whole folder");
            const Handle snaps = w.create_group(file, "snapshots");
            for (std::size_t i = 0; i < snapshots.size(); ++i)
              w.check(H5Lcreate_external(snapshots[i].file.c_str(), snapshots[i].path.c_str(),
                                         snaps.get(), snapshot_name(i).c_str(), H5P_DEFAULT,
                                         H5P_DEFAULT),
                      "cannot link a snapshot");
          },
          sync, index_size());
    });
    index_written = Clock::now();
    index_cost = index_written - start;
    snapshots_indexed = snapshots.size();
  }

  // Everything but the snapshots, for the index and the finished file alike.
  void write_common(const H5Writer& w, hid_t file, const char* layout) const {
    w.string_attribute(file, "onion_version", version);
    const BuildInfo& build = build_info();
    w.string_attribute(file, "git_commit", build.git_commit);
    w.string_attribute(
        file, "build",
        fmt::format("{}, {}, sanitizers {}", build.build_type, build.compiler, build.sanitizers));
    w.string_attribute(file, "libraries", library_versions());
    w.string_attribute(file, "created", created);
    w.string_attribute(file, "layout", layout);
    w.string_dataset(file, "config", config);
    const Handle history = w.create_group(file, "history");
    for (const HistoryColumn& c : columns) {
      const Handle set = w.vector_dataset(history.get(), c.name, c.rows, column_type(c));
      w.unit_attributes(set.get(), c.unit);
      if (!c.codes.empty()) w.string_attribute(set.get(), "codes", c.codes);
    }
    const Handle shell_group = w.create_group(file, "shells");
    for (const StoredField& f : shells) w.field(shell_group.get(), f.name, f.data, f.unit);
  }

  // The self-contained run.h5, sized from its parts: the core driver's growth by 64 KiB at
  // a time copied the file over and over.
  void write_finished_file() const {
    std::size_t expected = index_size();
    for (std::size_t i = 0; i < snapshots.size(); ++i) {
      std::error_code ec;
      if (i == 0 || snapshots[i].file != snapshots[i - 1].file)
        expected += fs::file_size(dir / snapshots[i].file, ec);
    }
    write_file_atomically(
        index_path(),
        [&](hid_t file, const fs::path& p) {
          const H5Writer w{p};
          write_common(w, file, "self-contained");
          const Handle snaps = w.create_group(file, "snapshots");
          for (std::size_t i = 0; i < snapshots.size(); ++i) {
            const fs::path part = dir / snapshots[i].file;
            const Handle source(H5Fopen(part.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
            if (source.get() < 0) fail(part, "cannot open snapshot");
            w.check(H5Ocopy(source.get(), snapshots[i].path.c_str(), snaps.get(),
                            snapshot_name(i).c_str(), H5P_DEFAULT, H5P_DEFAULT),
                    fmt::format("cannot copy snapshot {}", part.string()));
          }
        },
        Sync::now, expected);
  }

  // The size of the index or of the finished file without its snapshots, roughly.
  [[nodiscard]] std::size_t index_size() const {
    std::size_t values = 0;
    for (const HistoryColumn& c : columns) values += c.rows.size();
    for (const StoredField& f : shells) values += f.data.size();
    return 8 * values + 512 * (columns.size() + shells.size() + snapshots.size()) + config.size() +
           (std::size_t{1} << 16);
  }

  // The part files of a folder (and the history segments of earlier versions).
  void remove_parts(const std::vector<SnapshotSource>& keep) const {
    for (const char* sub : {"snapshots", "history"}) {
      std::error_code ec;
      for (const auto& entry : fs::directory_iterator(dir / sub, ec)) {
        const std::string name = std::string(sub) + "/" + entry.path().filename().string();
        const auto kept = [&](const SnapshotSource& s) { return s.file == name; };
        if (std::none_of(keep.begin(), keep.end(), kept)) fs::remove(entry.path(), ec);
      }
      if (keep.empty()) fs::remove(dir / sub, ec);  // only if empty
    }
  }

  void declare(const std::string& name, const UnitOf& unit, const std::string& codes) {
    auto it = std::find_if(columns.begin() + static_cast<std::ptrdiff_t>(declared), columns.end(),
                           [&](const HistoryColumn& c) { return c.name == name; });
    if (it == columns.end()) {
      // A column the resumed run's earlier version did not write.
      columns.push_back(
          {name, unit, codes,
           std::vector<double>(history_rows, std::numeric_limits<double>::quiet_NaN())});
      it = columns.end() - 1;
    }
    it->unit = unit;
    it->codes = codes;
    std::rotate(columns.begin() + static_cast<std::ptrdiff_t>(declared), it, it + 1);
    ++declared;
  }
};

RunOutput::RunOutput(const fs::path& dir, const std::string& config_toml, std::string version) {
  std::error_code ec;
  fs::create_directories(dir / "snapshots", ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("cannot create output directory '{}': {}", dir.string(), ec.message()));
  // Failures become exceptions carrying HDF5's own reason; the library's stack dump on stderr
  // would only repeat it.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  impl_ = std::make_unique<Impl>(dir, config_toml, std::move(version));
  // A new run owns its folder: parts of an earlier run there would be linked to nothing but
  // could be mistaken for this run's.
  impl_->remove_parts({});
  fs::create_directories(dir / "snapshots", ec);
  impl_->write_index();
}

RunOutput::RunOutput(RunOutput&&) noexcept = default;
RunOutput& RunOutput::operator=(RunOutput&&) noexcept = default;

RunOutput::~RunOutput() {
  // After a failed write the run has reported it; a second attempt would only repeat it.
  if (!impl_ || impl_->failed || impl_->finished) return;
  try {
    flush_history();
  } catch (const std::exception& e) {
    fmt::print(stderr, "onion: warning: history rows lost: {}\n", e.what());
  }
}

void RunOutput::write_snapshot(double t, std::optional<double> z,
                               const std::vector<FieldGroup>& groups) {
  const std::string file = Impl::snapshot_file(impl_->snapshots.size());
  impl_->guarded([&] { write_snapshot_file(file, t, z, groups); });
  impl_->snapshots.push_back({file, "/"});
  impl_->unsynced.push_back(impl_->dir / file);
  if (impl_->index_due()) impl_->write_index();
}

void RunOutput::write_snapshot_file(const std::string& file, double t, std::optional<double> z,
                                    const std::vector<FieldGroup>& groups) const {
  std::size_t expected = 4096;
  for (const auto& group : groups)
    for (const Field& f : group.second) expected += 8 * f.data.size() + 1024;
  write_file_atomically(
      impl_->dir / file,
      [&](hid_t h5, const fs::path& p) { write_snapshot_group(H5Writer{p}, h5, t, z, groups); },
      Sync::later, expected);
}

void RunOutput::declare_history(const std::vector<std::pair<std::string, UnitOf>>& columns) {
  for (const auto& [name, unit] : columns) declare_column(name, unit, "");
}

void RunOutput::declare_history_code(const std::string& name,
                                     const std::vector<std::string>& labels) {
  declare_column(name, {"code, see attribute codes", "", 1.0}, code_labels(labels));
}

void RunOutput::declare_column(const std::string& name, const UnitOf& unit,
                               const std::string& codes) {
  if (impl_->history_started)
    throw std::logic_error(fmt::format("history column {} declared after the first row", name));
  impl_->declare(name, unit, codes);
}

void RunOutput::append_history(std::span<const double> row) {
  Impl& impl = *impl_;
  if (row.size() != impl.declared)
    throw std::invalid_argument(
        fmt::format("history row has {} values for {} columns", row.size(), impl.declared));
  if (!impl.history_started) {
    // Columns of a resumed run that this version no longer writes end here.
    impl.columns.resize(impl.declared);
    impl.history_started = true;
  }
  for (std::size_t c = 0; c < row.size(); ++c) impl.columns[c].rows.push_back(row[c]);
  ++impl.history_rows;
}

void RunOutput::flush_history() {
  impl_->write_index();
}

void RunOutput::write_shells(const std::vector<Field>& fields) {
  for (const Field& f : fields) {
    auto same = [&](const StoredField& s) { return s.name == f.name; };
    std::erase_if(impl_->shells, same);
    impl_->shells.push_back({f.name, std::vector<double>(f.data.begin(), f.data.end()), f.unit});
  }
}

void RunOutput::finish() {
  Impl& impl = *impl_;
  impl.guarded([&] { impl.write_finished_file(); });
  impl.finished = true;
  impl.remove_parts({});
}

RunOutput::Position RunOutput::checkpoint_position() {
  // What a checkpoint refers to must survive a power cut as the checkpoint does; between
  // checkpoints a kill cannot lose what the page cache holds, and an fsync per snapshot
  // cost more than the snapshot.
  impl_->guarded([&] { sync_files(impl_->unsynced); });
  impl_->unsynced.clear();
  impl_->write_index(Sync::now);
  Position at;
  at.snapshots = impl_->snapshots.size();
  at.segment_rows = {static_cast<double>(impl_->history_rows)};
  return at;
}

RunOutput RunOutput::resume(const fs::path& dir, const std::string& config_toml,
                            std::string version, const Position& position) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  RunOutput out;
  out.impl_ = std::make_unique<Impl>(dir, config_toml, std::move(version));
  Impl& impl = *out.impl_;
  auto refuse = [&](const std::string& why) {
    return InputError(fmt::format("cannot restart in '{}': {}", dir.string(), why));
  };
  double rows = 0.0;
  for (const double r : position.segment_rows) rows += r;
  impl.history_rows = static_cast<std::size_t>(rows);
  const fs::path index = impl.index_path();
  {
    const Handle file(H5Fopen(index.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (file.get() < 0)
      throw refuse(fmt::format("run.h5 is missing or damaged ({})", hdf5_reason()));
    // The history up to the checkpoint, from the run.h5 of this version (in place) or of an
    // earlier one (virtual datasets over history/*.h5, which must then be whole).
    const Handle history(H5Gopen2(file.get(), "history", H5P_DEFAULT), H5Gclose);
    if (history.get() < 0) throw refuse("run.h5 has no /history");
    std::vector<std::string> names;
    const H5L_iterate_t collect = [](hid_t, const char* name, const H5L_info_t*,
                                     void* to) -> herr_t {
      static_cast<std::vector<std::string>*>(to)->emplace_back(name);
      return 0;
    };
    H5Literate(history.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names);
    for (const std::string& name : names) {
      const Handle set(H5Dopen2(history.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
      const Handle space(H5Dget_space(set.get()), H5Sclose);
      const hssize_t n = H5Sget_simple_extent_npoints(space.get());
      if (set.get() < 0 || n < 0 || static_cast<std::size_t>(n) < impl.history_rows)
        throw refuse(fmt::format("run.h5 holds fewer history rows than the checkpoint ({})", name));
      std::vector<double> values(static_cast<std::size_t>(n));
      if (n > 0 &&
          H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
        throw refuse(fmt::format("/history/{} in run.h5 is unreadable ({})", name, hdf5_reason()));
      values.resize(impl.history_rows);
      // Its unit is declared again by the resumed run (declare_history), or it is dropped.
      impl.columns.push_back({name,
                              {attribute_text(set.get(), "units"), "", 1.0},
                              attribute_text(set.get(), "codes"),
                              std::move(values)});
    }
    // The snapshots up to the checkpoint: where the index links them, or, in a finished
    // run.h5, kept in a part of their own that the new index links to.
    const Handle snaps(H5Gopen2(file.get(), "snapshots", H5P_DEFAULT), H5Gclose);
    if (snaps.get() < 0) throw refuse("run.h5 has no /snapshots");
    bool in_place = false;
    for (std::size_t i = 0; i < position.snapshots; ++i) {
      const std::string name = snapshot_name(i);
      if (H5Lexists(snaps.get(), name.c_str(), H5P_DEFAULT) <= 0)
        throw refuse(fmt::format("run.h5 has no snapshot {}", name));
      if (auto target = external_target(snaps.get(), name.c_str())) {
        impl.snapshots.push_back(std::move(*target));
      } else {
        impl.snapshots.push_back({"snapshots/finished.h5", "/snapshots/" + name});
        in_place = true;
      }
    }
    if (in_place) {
      // A hard link keeps the finished file under both names until the index replaces it.
      std::error_code ec;
      fs::create_directories(dir / "snapshots", ec);
      const fs::path kept = dir / "snapshots" / "finished.h5";
      fs::remove(kept, ec);
      fs::create_hard_link(index, kept, ec);
      if (ec) fs::copy_file(index, kept, ec);
      if (ec) throw refuse(fmt::format("cannot keep its snapshots: {}", ec.message()));
    }
  }
  // A kept part the restart links to must be whole: HDF5 refuses to open a truncated file
  // (its superblock records the end).
  for (const SnapshotSource& s : impl.snapshots) {
    if (!fs::exists(dir / s.file)) throw refuse(fmt::format("{} is missing", s.file));
    const hid_t part = H5Fopen((dir / s.file).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (part < 0) throw refuse(fmt::format("{} is damaged ({})", s.file, hdf5_reason()));
    H5Fclose(part);
  }
  // What the killed run wrote after its checkpoint is written again by the restarted run.
  impl.remove_parts(impl.snapshots);
  std::error_code ec;
  fs::create_directories(dir / "snapshots", ec);
  impl.write_index(Sync::now);
  return out;
}

std::size_t RunOutput::snapshots_written() const {
  return impl_->snapshots.size();
}

fs::path RunOutput::file() const {
  return impl_->index_path();
}

}  // namespace onion
