#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <doctest/doctest.h>
#include <hdf5.h>

#include "onion/core/error.hpp"
#include "onion/io/checkpoint.hpp"
#include "onion/sim/checkpoint_state.hpp"

using namespace onion;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const char* name) {
  const fs::path dir =
      fs::temp_directory_path() / ("onion-test-checkpoint-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// Values that a text format would round: the checkpoint must keep every bit.
State awkward_state() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  State s;
  s.t = 0.1 + 1e-17;
  s.step = 123456789;
  s.dt_prev = 1.0 / 3.0;
  s.core_mass = 2e-300;
  s.gas.resize(7);
  s.dark.resize(5);
  for (auto* a :
       {&s.gas.r, &s.gas.v, &s.gas.m, &s.gas.dm_edge, &s.gas.accel, &s.gas.dm, &s.gas.rho, &s.gas.u,
        &s.gas.p, &s.gas.q, &s.dark.r, &s.dark.v, &s.dark.m, &s.dark.m_int, &s.dark.accel})
    for (double& x : *a) x = uni(rng) * std::pow(10.0, 40.0 * uni(rng));
  s.dark.id = {7, 8, 11, 12, 40};
  return s;
}

std::string file_bytes(const fs::path& file) {
  std::string bytes(fs::file_size(file), '\0');
  std::ifstream(file, std::ios::binary)
      .read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("a state survives a checkpoint bit for bit") {
  const State s = awkward_state();
  Checkpoint cp;
  cp.config_toml = "[run]\nname = \"x\"\n";
  pack_state(s, cp);
  const fs::path file = scratch("a.h5");
  write_checkpoint(file, cp);
  const State r = unpack_state(read_checkpoint(file));
  CHECK(r.t == s.t);
  CHECK(r.step == s.step);
  CHECK(r.dt_prev == s.dt_prev);
  CHECK(r.core_mass == s.core_mass);
  CHECK(same_bits(r.gas.r, s.gas.r));
  CHECK(same_bits(r.gas.v, s.gas.v));
  CHECK(same_bits(r.gas.m, s.gas.m));
  CHECK(same_bits(r.gas.dm_edge, s.gas.dm_edge));
  CHECK(same_bits(r.gas.accel, s.gas.accel));
  CHECK(same_bits(r.gas.dm, s.gas.dm));
  CHECK(same_bits(r.gas.rho, s.gas.rho));
  CHECK(same_bits(r.gas.u, s.gas.u));
  CHECK(same_bits(r.gas.p, s.gas.p));
  CHECK(same_bits(r.gas.q, s.gas.q));
  CHECK(same_bits(r.dark.r, s.dark.r));
  CHECK(same_bits(r.dark.v, s.dark.v));
  CHECK(same_bits(r.dark.m, s.dark.m));
  CHECK(same_bits(r.dark.m_int, s.dark.m_int));
  CHECK(same_bits(r.dark.accel, s.dark.accel));
  CHECK(r.dark.id == s.dark.id);
  CHECK(read_checkpoint(file).config_toml == cp.config_toml);
}

TEST_CASE("a rewrite replaces the checkpoint whole") {
  Checkpoint a, b;
  a.scalars["x"] = 1.0;
  b.scalars["x"] = 2.0;
  const fs::path file = scratch("b.h5");
  write_checkpoint(file, a);
  write_checkpoint(file, b);
  CHECK(read_checkpoint(file).scalar("x") == 2.0);
  CHECK_FALSE(fs::exists(file.string() + ".tmp"));
}

TEST_CASE("missing, foreign and incomplete checkpoints are one-line input errors") {
  CHECK_THROWS_WITH_AS(read_checkpoint(scratch("none.h5")),
                       doctest::Contains("no such checkpoint file"), InputError);
  const fs::path text = scratch("text.h5");
  std::ofstream(text) << "not hdf5\n";
  CHECK_THROWS_WITH_AS(read_checkpoint(text), doctest::Contains("not an HDF5 file"), InputError);
  Checkpoint empty;
  const fs::path file = scratch("empty.h5");
  write_checkpoint(file, empty);
  CHECK_THROWS_WITH_AS(unpack_state(read_checkpoint(file)), doctest::Contains("no scalar t"),
                       InputError);
}

TEST_CASE("a checkpoint with a flipped bit in its data is refused, naming the file and dataset") {
  // A value whose 8 bytes occur once in the file, to find the data by.
  const double marker = 1234.5678901234567;
  Checkpoint cp;
  cp.arrays["gas.r"] = std::vector<double>(100, 0.5);
  cp.arrays["gas.r"][42] = marker;
  cp.scalars["x"] = 2.0;
  const fs::path file = scratch("flipped.h5");
  write_checkpoint(file, cp);
  std::string bytes = file_bytes(file);
  char pattern[sizeof marker];
  std::memcpy(pattern, &marker, sizeof marker);
  const std::size_t at = bytes.find(std::string(pattern, sizeof marker));
  REQUIRE(at != std::string::npos);
  bytes[at] = static_cast<char>(bytes[at] ^ 1);  // the last bit of the mantissa: 1e-13 off
  std::ofstream(file, std::ios::binary) << bytes;
  const std::string expected = file.string() + "': dataset gas.r unreadable or damaged";
  CHECK_THROWS_WITH_AS(read_checkpoint(file), doctest::Contains(expected.c_str()), InputError);
}

TEST_CASE("a checkpoint whose input text was altered is refused; one without checksums is read") {
  Checkpoint cp;
  cp.config_toml = "[run]\nname = \"marker-of-the-config\"\n";
  cp.source_file = "runs/marker-of-the-source.toml";
  cp.scalars["x"] = 2.0;
  for (const char* marker : {"marker-of-the-config", "marker-of-the-source"}) {
    const fs::path file = scratch("strings.h5");
    write_checkpoint(file, cp);
    std::string bytes = file_bytes(file);
    const std::size_t at = bytes.find(marker);
    REQUIRE(at != std::string::npos);
    bytes[at] = 'M';
    std::ofstream(file, std::ios::binary) << bytes;
    CHECK_THROWS_WITH_AS(read_checkpoint(file), doctest::Contains("damaged (its checksum"),
                         InputError);
  }
  // As written before the strings had checksums.
  const fs::path old = scratch("no-crc.h5");
  write_checkpoint(old, cp);
  const hid_t h5 = H5Fopen(old.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(h5 >= 0);
  for (const char* name : {"config", "source_file"}) {
    const hid_t set = H5Dopen2(h5, name, H5P_DEFAULT);
    REQUIRE(set >= 0);
    CHECK(H5Adelete(set, "crc32") >= 0);
    H5Dclose(set);
  }
  H5Fclose(h5);
  const Checkpoint back = read_checkpoint(old);
  CHECK(back.config_toml == cp.config_toml);
  CHECK(back.source_file == cp.source_file);
}
