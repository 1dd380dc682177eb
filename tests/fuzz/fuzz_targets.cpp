// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz targets for every parser of user files. One entry point, LLVMFuzzerTestOneInput, serves
// both builds: libFuzzer (clang, -fsanitize=fuzzer,address,undefined; tests/fuzz/run_fuzz.sh)
// and the replay program of the normal build (fuzz_replay.cpp), which runs the kept corpus,
// seeds and every crasher found, as a regression test. The target is chosen by the environment
// variable INTERLOCK_FUZZ_TARGET (libFuzzer owns main and its flags).
//
// The contract checked, beyond "no crash, no sanitizer report": a parser either accepts the
// input or throws a std::runtime_error / std::invalid_argument whose message names the file.
// Any other exception, or a message without the file's name, aborts: it is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "bed/bedfile.hpp"
#include "contact/mesh_io.hpp"
#include "shapes/polyhedron.hpp"
#include "shapes/stl.hpp"
#include "studies/calibrate/calibrate.hpp"
#include "studies/cli/contact_json.hpp"
#include "studies/config/bed_config.hpp"
#include "studies/config/soil_file.hpp"
#include "studies/config/wheel_config.hpp"
#include "studies/converge/converge.hpp"
#include "studies/diagnose/diagnose.hpp"
#include "studies/io/measured.hpp"
#include "studies/sweep/sweep.hpp"
#include "studies/table/table.hpp"
#include "studies/verdict/verdict.hpp"
#include "wheel/rig.hpp"

namespace {
using namespace interlock;

struct Target {
  const char* file_name;  // the input is written to a file of this name (the extension matters)
  std::function<void(const std::string& path, const std::string& bytes)> parse;
};

// Small inputs only: a parser's cost, not the fuzzer's, should bound an iteration.
const std::map<std::string, Target>& targets() {
  static const std::map<std::string, Target> t = {
      {"wheel_config", {"wheel.yaml", [](const std::string& p, const std::string&) { studies::loadWheelConfig(p); }}},
      {"bed_config", {"bed.yaml", [](const std::string& p, const std::string&) { studies::loadBedSpec(p); }}},
      {"sweep_config", {"sweep.yaml", [](const std::string& p, const std::string&) { studies::loadSweepConfig(p); }}},
      {"table_config", {"table.yaml", [](const std::string& p, const std::string&) { studies::loadTableConfig(p); }}},
      {"calibrate_config",
       {"calibrate.yaml", [](const std::string& p, const std::string&) { studies::loadCalibrationConfig(p); }}},
      // The study plans: their override maps are merged onto base.yaml before their fields are read.
      {"converge_config",
       {"converge.yaml", [](const std::string& p, const std::string&) { studies::loadConvergeConfig(p); }}},
      {"verdict_config", {"verdict.yaml", [](const std::string& p, const std::string&) { studies::loadVerdictConfig(p); }}},
      {"diagnose_plan",
       {"diagnose.yaml",
        [](const std::string& p, const std::string&) {
          const std::string d = p.substr(0, p.rfind('/'));
          studies::loadDiagnoseConfig(d + "/base_measured.csv", d + "/base.yaml", p);
        }}},
      {"soil", {"soil.yaml", [](const std::string& p, const std::string&) { terra::loadSoil(p); }}},
      {"measured_csv", {"measured.csv", [](const std::string& p, const std::string&) { studies::readMeasured(p); }}},
      {"stl_mesh", {"wheel.stl", [](const std::string& p, const std::string&) { readStlMesh(p); }}},
      {"obj_shape", {"grain.obj", [](const std::string& p, const std::string&) { readPolyhedronFile(p); }}},
      {"xyz_shape", {"grain.xyz", [](const std::string& p, const std::string&) { readPolyhedronFile(p); }}},
      {"stl_shape", {"grain.stl", [](const std::string& p, const std::string&) { readPolyhedronFile(p, 1e-3); }}},
      {"contact_json",
       {"pairs.json",
        [](const std::string& p, const std::string&) { cli::runContactJson(p, Backend::CcdGjkEpa, false); }}},
      // Bed files as they are on disk (the header and checksum guard the payload) ...
      {"bed_file", {"bed.ilbed", [](const std::string& p, const std::string&) { bed::readBedFile(p, 1); }}},
      // ... and their payload past a valid header, so the world's own reader is exercised.
      {"bed_payload",
       {"payload.ilbed",
        [](const std::string& p, const std::string& b) {
          bed::unpackBed(bed::sealBedPayload(b), p, 1, "fix");
        }}},
      // A wheel checkpoint's payload past a valid header, read as `wheel --resume` reads it.
      {"checkpoint_payload",
       {"checkpoint.ilck",
        [](const std::string& p, const std::string& b) {
          wheel::RigParams rp;  // the seed checkpoint's run: slip 0.3, 2 rad/s, 1 N (corpus/README.md)
          rp.load_N = 1;
          wheel::Rig::resume(bed::sealBedPayload(b), p, rp, 1);
        }}},
  };
  return t;
}

const Target& chosen() {
  static const Target* t = [] {
    const char* name = std::getenv("INTERLOCK_FUZZ_TARGET");
    if (!name || !targets().count(name)) {
      std::fprintf(stderr, "set INTERLOCK_FUZZ_TARGET to one of:");
      for (const auto& [n, _] : targets()) std::fprintf(stderr, " %s", n.c_str());
      std::fprintf(stderr, "\n");
      std::exit(2);
    }
    return &targets().at(name);
  }();
  return *t;
}

// The inputs' folder, holding the files that configs may name beside them: base.yaml (a wheel
// config, for sweep and calibration configs) and soil.yaml (for table configs).
std::string workDir() {
  static const std::string d = [] {
    char tmpl[] = "/tmp/interlock-fuzz-XXXXXX";
    const char* p = mkdtemp(tmpl);
    if (!p) std::abort();
    const std::string dir(p), src(INTERLOCK_SOURCE_DIR);
    auto copy = [&](const std::string& from, const std::string& to) {
      std::ifstream in(src + "/" + from, std::ios::binary);
      std::ofstream(dir + "/" + to, std::ios::binary) << in.rdbuf();
    };
    copy("studies/configs/wheel_tiny.yaml", "base.yaml");
    copy("wheel/soils/mms_default.yaml", "base_soil.yaml");
    copy("tests/fuzz/corpus/measured_csv/synth_rolling.csv", "base_measured.csv");
    // Removed at a normal exit; a finding aborts and leaves it, with the input, to look at.
    static std::string to_remove;
    to_remove = dir;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(to_remove, ec);
    });
    return dir;
  }();
  return d;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Target& t = chosen();
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::string path = workDir() + "/" + t.file_name;
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  static const bool verbose = std::getenv("INTERLOCK_FUZZ_VERBOSE") != nullptr;
  // A clean refusal: the documented error types, naming the file.
  auto refused = [&](const std::exception& e) {
    if (verbose) std::fprintf(stderr, "  refused: %s\n", e.what());
    if (!std::strstr(e.what(), t.file_name)) {
      std::fprintf(stderr, "finding: error does not name the file '%s': %s\n", t.file_name, e.what());
      std::abort();
    }
  };
  try {
    t.parse(path, bytes);
    if (verbose) std::fprintf(stderr, "  accepted\n");
  } catch (const std::invalid_argument& e) {
    refused(e);
  } catch (const std::runtime_error& e) {
    refused(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "finding: unexpected exception type (%s): %s\n", typeid(e).name(), e.what());
    std::abort();
  }
  return 0;
}
