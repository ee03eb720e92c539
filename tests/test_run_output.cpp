#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <hdf5.h>

#include "onion/core/error.hpp"
#include "onion/io/run_output.hpp"

using namespace onion;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const char* name) {
  const fs::path dir = fs::path(ONION_BINARY_DIR) / "test-output" / name;
  fs::remove_all(dir);
  return dir;
}

// Read-only access to a finished file through the plain C API, as an outside reader would.
class Reader {
 public:
  explicit Reader(const fs::path& file)
      : file_(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {
    REQUIRE(file_ >= 0);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader() { H5Fclose(file_); }

  bool exists(const char* path) const { return H5Lexists(file_, path, H5P_DEFAULT) > 0; }

  std::vector<double> doubles(const std::string& path) const {
    const hid_t set = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
    REQUIRE(set >= 0);
    const hid_t space = H5Dget_space(set);
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    std::vector<double> values(n);
    if (n > 0)
      CHECK(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    H5Sclose(space);
    H5Dclose(set);
    return values;
  }

  // The class of the stored element type (H5T_FLOAT, H5T_INTEGER, ...).
  H5T_class_t type_class(const std::string& path) const {
    const hid_t set = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
    const hid_t type = H5Dget_type(set);
    const H5T_class_t result = H5Tget_class(type);
    H5Tclose(type);
    H5Dclose(set);
    return result;
  }

  std::string string_dataset(const std::string& path) const {
    const hid_t set = H5Dopen2(file_, path.c_str(), H5P_DEFAULT);
    REQUIRE(set >= 0);
    const hid_t type = H5Dget_type(set);
    char* text = nullptr;
    CHECK(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) >= 0);
    std::string result(text);
    H5free_memory(text);
    H5Tclose(type);
    H5Dclose(set);
    return result;
  }

  std::string string_attribute(const std::string& object, const char* name) const {
    // Open the object first, as h5py does: through an external link, H5Aopen_by_name alone
    // leaves the snapshot file closed, and a variable-length string cannot be read from it.
    const hid_t holder = H5Oopen(file_, object.c_str(), H5P_DEFAULT);
    REQUIRE(holder >= 0);
    const hid_t attr = H5Aopen(holder, name, H5P_DEFAULT);
    REQUIRE(attr >= 0);
    const hid_t type = H5Aget_type(attr);
    CHECK(H5Tis_variable_str(type) > 0);
    CHECK(H5Tget_cset(type) == H5T_CSET_UTF8);
    char* text = nullptr;
    CHECK(H5Aread(attr, type, &text) >= 0);
    std::string result(text);
    H5free_memory(text);
    H5Tclose(type);
    H5Aclose(attr);
    H5Oclose(holder);
    return result;
  }

  double double_attribute(const std::string& object, const char* name) const {
    const hid_t attr = H5Aopen_by_name(file_, object.c_str(), name, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(attr >= 0);
    double value = 0.0;
    CHECK(H5Aread(attr, H5T_NATIVE_DOUBLE, &value) >= 0);
    H5Aclose(attr);
    return value;
  }

  bool has_attribute(const std::string& object, const char* name) const {
    return H5Aexists_by_name(file_, object.c_str(), name, H5P_DEFAULT) > 0;
  }

 private:
  hid_t file_;
};

const std::string config = "[run]\nname = \"test\"  # ünïcode\nt_end = 2.0\n";

}  // namespace

TEST_CASE("run.h5 holds config, snapshots, history and shells") {
  const fs::path dir = fresh_dir("full") / "nested";
  const std::vector<double> r0{0.0, 1.0, 2.0};
  const std::vector<double> rho0{5.0, 4.0};
  const std::vector<double> r1{0.0, 0.9, 1.8};
  const std::vector<double> dark_r{0.5, 1.5, 2.5, 3.5};
  {
    RunOutput out(dir, config, "0.1.0-test");
    CHECK(out.file() == dir / "run.h5");
    CHECK(out.snapshots_written() == 0);
    out.write_snapshot(
        0.0, std::nullopt,
        {{"gas",
          {{"r", r0, {"code length", "", 1.0}}, {"rho", rho0, {"code density", "g/cm**3", 4.0}}}}});
    out.write_snapshot(1.5, 3.0,
                       {{"gas", {{"r", r1, {"code length", "", 1.0}}}},
                        {"dark", {{"r", dark_r, {"dark length", "", 1.0}}}}});
    CHECK(out.snapshots_written() == 2);

    out.declare_history({{"t", {"code time", "s", 2.0}}, {"E_tot", {"code energy", "erg", 3.0}}});
    out.declare_history_code("limiter", {"dyn", "courant", "cool"});
    out.append_history(std::vector<double>{0.0, -1.0, 0.0});
    out.append_history(std::vector<double>{0.1, -1.1, 1.0});
    out.flush_history();
    out.append_history(std::vector<double>{0.2, -1.2, 2.0});
    CHECK_THROWS_AS(out.append_history(std::vector<double>{0.3}), std::invalid_argument);
    CHECK_THROWS_AS(out.declare_history({{"late", {"s", "s", 1.0}}}), std::logic_error);
    out.flush_history();
    out.append_history(std::vector<double>{0.3, -1.3, 1.0});  // left for the destructor

    const std::vector<double> t_shock_old{9.0, 9.0};
    const std::vector<double> t_shock{1.0, 2.0, 3.0};
    const std::vector<double> m{0.5, 1.0, 1.5};
    out.write_shells({{"t_shock", t_shock_old, {"code time", "", 1.0}}});
    out.write_shells(
        {{"m", m, {"code mass", "", 1.0}}, {"t_shock", t_shock, {"code time", "", 1.0}}});
  }

  const Reader file(dir / "run.h5");
  CHECK(file.string_dataset("/config") == config);
  CHECK(file.string_attribute("/", "onion_version") == "0.1.0-test");
  const std::string created = file.string_attribute("/", "created");
  CHECK(created.size() == 20);
  CHECK(created.back() == 'Z');

  CHECK(file.doubles("/snapshots/000000/gas/r") == r0);
  CHECK(file.doubles("/snapshots/000000/gas/rho") == rho0);
  CHECK(file.string_attribute("/snapshots/000000/gas/rho", "units") == "code density");
  CHECK(file.string_attribute("/snapshots/000000/gas/rho", "unit") == "g/cm**3");
  CHECK(file.double_attribute("/snapshots/000000/gas/rho", "to_cgs") == 4.0);
  CHECK(file.double_attribute("/snapshots/000000", "t") == 0.0);
  CHECK_FALSE(file.has_attribute("/snapshots/000000", "z"));
  CHECK_FALSE(file.exists("/snapshots/000000/dark"));

  CHECK(file.doubles("/snapshots/000001/gas/r") == r1);
  CHECK(file.doubles("/snapshots/000001/dark/r") == dark_r);
  CHECK(file.string_attribute("/snapshots/000001/dark/r", "units") == "dark length");
  CHECK(file.double_attribute("/snapshots/000001", "t") == 1.5);
  CHECK(file.double_attribute("/snapshots/000001", "z") == 3.0);

  CHECK(file.doubles("/history/t") == std::vector<double>{0.0, 0.1, 0.2, 0.3});
  CHECK(file.doubles("/history/E_tot") == std::vector<double>{-1.0, -1.1, -1.2, -1.3});
  CHECK(file.doubles("/history/limiter") == std::vector<double>{0.0, 1.0, 2.0, 1.0});
  CHECK(file.type_class("/history/limiter") == H5T_INTEGER);
  CHECK(file.type_class("/history/t") == H5T_FLOAT);
  CHECK(file.string_attribute("/history/limiter", "codes") == "0:dyn 1:courant 2:cool");
  CHECK(file.string_attribute("/history/E_tot", "units") == "code energy");
  CHECK(file.string_attribute("/history/E_tot", "unit") == "erg");
  CHECK(file.double_attribute("/history/E_tot", "to_cgs") == 3.0);
  CHECK(file.string_attribute("/history/limiter", "unit").empty());
  CHECK_FALSE(file.exists("/history/late"));

  CHECK(file.doubles("/shells/t_shock") == std::vector<double>{1.0, 2.0, 3.0});
  CHECK(file.doubles("/shells/m") == std::vector<double>{0.5, 1.0, 1.5});
  CHECK(file.string_attribute("/shells/m", "units") == "code mass");
}

TEST_CASE("a written snapshot is readable while the file is still open") {
  const fs::path dir = fresh_dir("flushed");
  const std::vector<double> r{1.0, 2.0};
  RunOutput out(dir, config, "test");
  out.write_snapshot(0.0, std::nullopt, {{"gas", {{"r", r, {"code length", "", 1.0}}}}});
  // A second, read-only open of the same file sees what the flush wrote, as a reader would
  // after the writer had been killed.
  const Reader file(dir / "run.h5");
  CHECK(file.doubles("/snapshots/000000/gas/r") == r);
}

TEST_CASE("an output directory that cannot be created is reported with its path") {
  const fs::path dir = fresh_dir("blocked");
  fs::create_directories(dir);
  const fs::path blocker = dir / "file";
  std::FILE* f = std::fopen(blocker.c_str(), "w");
  REQUIRE(f != nullptr);
  std::fclose(f);
  const fs::path bad = blocker / "out";
  try {
    RunOutput out(bad, config, "test");
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(bad.string()) != std::string::npos);
  }
}

TEST_CASE("a file that cannot be created is reported with its path") {
  const fs::path dir = fresh_dir("unwritable");
  fs::create_directories(dir / "run.h5");  // a directory where the file should go
  try {
    RunOutput out(dir, config, "test");
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find((dir / "run.h5").string()) != std::string::npos);
  }
}

TEST_CASE("a resumed output keeps what was written up to the checkpoint and drops the rest") {
  const fs::path dir = fresh_dir("resume");
  const std::vector<double> r{1.0, 2.0};
  RunOutput::Position at;
  {
    RunOutput out(dir, config, "test");
    out.declare_history({{"t", {"code time", "s", 2.0}}});
    for (int k = 0; k < 3; ++k) {
      const double t = k;
      out.append_history(std::span<const double>(&t, 1));
      out.write_snapshot(t, std::nullopt, {{"gas", {{"r", r, {"code length", "", 1.0}}}}});
      if (k == 1) at = out.checkpoint_position();
    }
    const double late = 9.0;
    out.append_history(std::span<const double>(&late, 1));  // lost with the killed run
  }
  CHECK(at.snapshots == 2);
  RunOutput resumed = RunOutput::resume(dir, config, "test", at);
  resumed.declare_history({{"t", {"code time", "s", 2.0}}});
  {
    const Reader file(dir / "run.h5");
    CHECK(file.doubles("/history/t") == std::vector<double>{0.0, 1.0});
    CHECK(file.exists("/snapshots/000001"));
    CHECK_FALSE(file.exists("/snapshots/000002"));
  }
  CHECK_FALSE(fs::exists(dir / "snapshots" / "000002.h5"));
  const double t = 2.5;
  resumed.append_history(std::span<const double>(&t, 1));
  resumed.write_snapshot(t, std::nullopt, {{"gas", {{"r", r, {"code length", "", 1.0}}}}});
  resumed.flush_history();
  const Reader file(dir / "run.h5");
  CHECK(file.doubles("/history/t") == std::vector<double>{0.0, 1.0, 2.5});
  CHECK(file.double_attribute("/snapshots/000002", "t") == 2.5);
}

TEST_CASE("a finished run.h5 stands alone, and a run resumed from it keeps its snapshots") {
  const fs::path dir = fresh_dir("finished");
  const std::vector<double> r{1.0, 2.0};
  RunOutput::Position at;
  {
    RunOutput out(dir, config, "test");
    out.declare_history({{"t", {"code time", "s", 2.0}}});
    out.declare_history_code("limiter", {"dyn", "courant"});
    for (int k = 0; k < 4; ++k) {
      const std::vector<double> row{static_cast<double>(k), static_cast<double>(k % 2)};
      out.append_history(row);
      out.write_snapshot(k, 10.0 - k, {{"gas", {{"r", r, {"code length", "", 1.0}}}}});
      if (k == 2) at = out.checkpoint_position();
    }
    out.write_shells({{"m", r, {"code mass", "", 1.0}}});
    out.finish();
  }
  CHECK_FALSE(fs::exists(dir / "snapshots"));
  const fs::path alone = fresh_dir("finished-copy") / "run.h5";
  fs::create_directories(alone.parent_path());
  fs::copy_file(dir / "run.h5", alone);
  {
    const Reader file(alone);
    CHECK(file.string_attribute("/", "layout") == "self-contained");
    CHECK(file.string_dataset("/config") == config);
    CHECK(file.doubles("/history/t") == std::vector<double>{0.0, 1.0, 2.0, 3.0});
    CHECK(file.type_class("/history/limiter") == H5T_INTEGER);
    CHECK(file.string_attribute("/history/limiter", "codes") == "0:dyn 1:courant");
    CHECK(file.doubles("/shells/m") == r);
    for (int k = 0; k < 4; ++k) {
      const std::string snap = "/snapshots/00000" + std::to_string(k);
      CHECK(file.doubles(snap + "/gas/r") == r);
      CHECK(file.string_attribute(snap + "/gas/r", "units") == "code length");
      CHECK(file.double_attribute(snap, "t") == k);
      CHECK(file.double_attribute(snap, "z") == 10.0 - k);
    }
  }
  // Restarted from the checkpoint at the third snapshot, as --restart of a finished run with
  // a later t_end would be.
  RunOutput resumed = RunOutput::resume(dir, config, "test", at);
  resumed.declare_history({{"t", {"code time", "s", 2.0}}});
  resumed.declare_history_code("limiter", {"dyn", "courant"});
  const std::vector<double> row{2.5, 1.0};
  resumed.append_history(row);
  resumed.write_snapshot(2.5, 7.5, {{"gas", {{"r", r, {"code length", "", 1.0}}}}});
  resumed.flush_history();
  {
    const Reader file(dir / "run.h5");
    CHECK(file.doubles("/history/t") == std::vector<double>{0.0, 1.0, 2.0, 2.5});
    CHECK(file.doubles("/history/limiter") == std::vector<double>{0.0, 1.0, 0.0, 1.0});
    CHECK(file.double_attribute("/snapshots/000001", "t") == 1.0);
    CHECK(file.double_attribute("/snapshots/000003", "t") == 2.5);
    CHECK_FALSE(file.exists("/snapshots/000004"));
  }
  resumed.finish();
  CHECK_FALSE(fs::exists(dir / "snapshots"));
  const Reader file(dir / "run.h5");
  CHECK(file.double_attribute("/snapshots/000002", "t") == 2.0);
  CHECK(file.double_attribute("/snapshots/000003", "t") == 2.5);
}

TEST_CASE("a restart refuses a truncated snapshot of a run that did not finish") {
  const fs::path dir = fresh_dir("truncated");
  const std::vector<double> r(1000, 1.0);
  RunOutput::Position at;
  {
    RunOutput out(dir, config, "test");
    out.write_snapshot(0.0, std::nullopt, {{"gas", {{"r", r, {"code length", "", 1.0}}}}});
    at = out.checkpoint_position();
  }  // killed: the index and its parts stay
  const fs::path part = dir / "snapshots" / "000000.h5";
  fs::resize_file(part, fs::file_size(part) / 2);
  CHECK_THROWS_WITH_AS(RunOutput::resume(dir, config, "test", at),
                       doctest::Contains("snapshots/000000.h5 is damaged"), InputError);
}
