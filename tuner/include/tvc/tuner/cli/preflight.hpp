// The go/no-go check before a header's image goes onto a board (tvc-tune preflight,
// docs/commands/preflight.md): one verdict per line of a checklist, GO when none fails.
//   header      the header reads and every figure is in range (ConfigFromHeader's checks)
//   provenance  it was tuned for the airframe, motor and scenario given (their content hashes,
//               and the estimator's figures: HeaderMismatchWarnings)
//   verdict     the tuning run accepted it (kProvenanceVerdict "validated"), not --force
//   margins     it meets the airframe's margin limits at rail exit, max q and burnout
//   robustness  no row of the robustness sweep is worse than the start beyond
//               kRobustnessTolerancePercent (flown here, or read from the sweep's report); a roll
//               row only warns when the scenario draws no roll (the tuning never flew any)
//   authority   full gimbal holds the angle of attack of the scenario's strongest steady wind at
//               rail exit, max q and burnout (the control-authority sum of docs/EXAMPLES.md)
//   image       the .hex was built from exactly this header (its embedded header hash)
// A failed line says what to run to fix it. The checks are here; cli/cmd_preflight.cpp parses
// the command line and prints.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tvc/core/sil.hpp"
#include "tvc/tuner/cli/world.hpp"
#include "tvc/tuner/formats/json_writer.hpp"

namespace tvc::tuner {

enum class CheckStatus { kPass, kWarn, kFail };
const char* CheckStatusName(CheckStatus s);  // "PASS", "WARN", "FAIL"

struct PreflightCheck {
  std::string name;  // header, provenance, verdict, margins, robustness, authority, image
  CheckStatus status = CheckStatus::kPass;
  std::string summary;  // one line
  std::vector<std::string> details;
  std::string fix;  // what to run; set on a FAIL
};

struct PreflightInputs {
  std::string gains_path;
  World world;
  std::optional<std::string> image;
  std::optional<std::string> robustness_report;  // the sweep's report, read instead of flying
  std::optional<std::string> against;            // the robustness start; default: the tuner's start
  int flights = 48;                              // per robustness row when flown
  uint64_t seed = 1;
  int threads = 0;
  SilOptions sil;
  double step_s = 0.0;  // the margins' physics step (0: the core's default)
};

struct PreflightResult {
  std::string header_hash;  // of the header file's bytes (GainsHeaderHash)
  std::vector<PreflightCheck> checks;
  double seconds = 0.0;
  bool go() const;
};

// Throws std::runtime_error for input that is not there or not what it claims (a missing header
// or image file, a robustness report that is not the sweep's JSON); a header that does not read
// is the "header" line's FAIL.
PreflightResult Preflight(const PreflightInputs& inputs);

Json PreflightReportJson(const PreflightInputs& inputs, const PreflightResult& result);

}  // namespace tvc::tuner
