#pragma once
// Exit codes of locstudio-batch (documented in --help).

namespace locstudio {
class Status;
}  // namespace locstudio

namespace locstudio::batch {

enum ExitCode : int {
  kExitOk = 0,
  kExitInputError = 1,   // an input file is missing, unreadable, malformed or too large, or its data cannot
                         // give what was asked (no common time range, too few poses)
  kExitUsageError = 2,   // bad command line or parameter value
  kExitOutputError = 3,  // an output could not be written
  kExitInternalError = 4,
  kExitRegression = 5,  // report --fail-on-regression: an accuracy metric got worse than allowed
};

inline constexpr const char* kExitCodeHelp =
    "Exit codes:\n"
    "  0  success\n"
    "  1  input error: a file is missing, unreadable, not a regular file, too large or malformed (the message "
    "names file and line), or its data cannot give what was asked (e.g. no common time range to evaluate)\n"
    "  2  usage error: unknown option, bad parameter value or out-of-range setting (e.g. an initial pose off "
    "the map)\n"
    "  3  output error: an output file or folder could not be written\n"
    "  4  internal error\n"
    "  5  report --fail-on-regression: an accuracy metric is worse than the --compare report's by more than PCT\n"
    "  130, 143  stopped by SIGINT or SIGTERM: outputs being written are removed, earlier ones stay as they were\n";

// Maps an engine Status to the exit code a script should see.
int ExitCodeFor(const Status& status);

}  // namespace locstudio::batch
