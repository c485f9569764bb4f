#pragma once
// Errors at the boundaries. Anything that reads a file, parses an option or talks to a device
// throws one of these with a message that names the thing and the problem; only a tool's main()
// turns them into text and an exit code. Inside the library, invariants are asserts.
#include <stdexcept>
#include <string>

namespace cylacc {

// Bad input: a malformed or hostile file, an impossible option value, an unusable mesh.
// `subject` is what the user has to look at (a path, "synthetic:rotor", an option name).
class InputError : public std::runtime_error {
public:
    InputError(std::string subject, const std::string& problem)
        : std::runtime_error(subject.empty() ? problem : subject + ": " + problem),
          subject_(std::move(subject)), problem_(problem) {}
    const std::string& subject() const { return subject_; }
    const std::string& problem() const { return problem_; }

private:
    std::string subject_;
    std::string problem_;
};

// The command line itself is wrong (unknown option, missing argument); exits with kUsage.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace cylacc
