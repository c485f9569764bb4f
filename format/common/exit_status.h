#pragma once
// Exit codes shared by cylacc-bake, cylacc-validate and cylacc-render.
namespace cylacc {

enum ExitStatus : int {
    kExitOk = 0,       // the job was done (validate: the archive is valid)
    kExitFailure = 1,  // bad input, a failed check, an I/O or device error
    kExitUsage = 2,    // the command line was wrong; nothing was read or written
};

}  // namespace cylacc
