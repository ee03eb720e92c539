#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <doctest/doctest.h>

#include "onion/io/json.hpp"

using namespace onion;
namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("scalars keep insertion order and their types") {
  JsonObject o;
  o.set("zeta", 1).set("alpha", 2L).set("yes", true).set("no", false).set("name", "run");
  CHECK(o.dump(0) == R"({"zeta": 1, "alpha": 2, "yes": true, "no": false, "name": "run"})");
}

TEST_CASE("an existing key is replaced in place") {
  JsonObject o;
  o.set("a", 1).set("b", 2).set("a", std::string("x"));
  CHECK(o.dump(0) == R"({"a": "x", "b": 2})");
}

TEST_CASE("doubles round-trip and non-finite values become null") {
  JsonObject o;
  o.set("tenth", 0.1)
      .set("third", 1.0 / 3.0)
      .set("big", 1e300)
      .set("tiny", -5e-324)
      .set("nan", std::nan(""))
      .set("inf", std::numeric_limits<double>::infinity())
      .set("list", std::vector<double>{1.5, -std::numeric_limits<double>::infinity(), 2.0});
  const std::string text = o.dump(0);
  CHECK(text == R"({"tenth": 0.1, "third": 0.3333333333333333, "big": 1e+300, "tiny": -5e-324, )"
                R"("nan": null, "inf": null, "list": [1.5, null, 2]})");
  CHECK(std::stod("0.3333333333333333") == 1.0 / 3.0);
}

TEST_CASE("strings are escaped") {
  JsonObject o;
  o.set("quote \" backslash \\", "tab\there\nnew line \x01 \x1f caf\xc3\xa9 /");
  CHECK(o.dump(0) ==
        "{\"quote \\\" backslash \\\\\": \"tab\\there\\nnew line \\u0001 \\u001f caf\xc3\xa9 /\"}");
}

TEST_CASE("nested objects are indented") {
  JsonObject inner;
  inner.set("M_s", 2.5).set("empty", JsonObject{});
  JsonObject o;
  o.set("run", "t").set("result", inner).set("v", std::vector<double>{});
  CHECK(o.dump() ==
        "{\n"
        "  \"run\": \"t\",\n"
        "  \"result\": {\n"
        "    \"M_s\": 2.5,\n"
        "    \"empty\": {}\n"
        "  },\n"
        "  \"v\": []\n"
        "}");
  CHECK(o.dump(0) == R"({"run": "t", "result": {"M_s": 2.5, "empty": {}}, "v": []})");
  CHECK(JsonObject{}.dump() == "{}");
}

TEST_CASE("atomic write replaces the file and leaves no temporary behind") {
  const fs::path dir = fs::path(ONION_BINARY_DIR) / "test-output" / "json";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "summary.json";
  write_text_atomic(file, "old");
  write_text_atomic(file, "{\"new\": 1}\n");
  CHECK(read_all(file) == "{\"new\": 1}\n");
  CHECK_FALSE(fs::exists(dir / "summary.json.tmp"));

  const fs::path missing = dir / "no-such-dir" / "summary.json";
  try {
    write_text_atomic(missing, "x");
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) ==
          "cannot write '" + missing.string() + ".tmp': No such file or directory");
  }
}
