#pragma once
// Running another program (gnuplot, sbatch) and taking what it prints; forking a child process
// that reports back through a pipe (a sweep's workers, a supervised run).

#include <sys/types.h>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace wmsim {

struct ProgramResult {
  int status = 0;                ///< the wait status (WIFEXITED, WEXITSTATUS, ...)
  std::string output;            ///< what it wrote on standard output and standard error, interleaved
  bool succeeded() const;        ///< exited with status 0
  std::string describe() const;  ///< "exit status 3", "killed by signal 9"
};

// Runs argv[0] (looked up in PATH) with the other words as its arguments, no input, and waits for
// it. A program that cannot be started at all is a std::runtime_error "cannot run PROGRAM: why".
ProgramResult run_program(const std::vector<std::string>& argv);

// A forked child and the read end of its message pipe (non-blocking, close-on-exec).
struct ForkedChild {
  pid_t pid = -1;
  int msg_fd = -1;
};

// Forks a child that dies with this process (PR_SET_PDEATHSIG, also when this one is killed
// outright) and runs body(write end of the pipe), which must not return (it ends with _exit).
// Unwritten output is flushed first, so the child inherits none. std::runtime_error naming `what`
// when the pipe or the fork fails.
ForkedChild fork_child(const std::function<void(int msg_fd)>& body, const char* what);

// Writes all of `message` to fd, as far as it goes (a child's last words: errors are ignored).
void write_message(int fd, std::string_view message);
// Appends what can be read from the non-blocking fd now, or until its end.
void read_messages(int fd, std::string& into);

}  // namespace wmsim
