// Running another program (base/process.hpp): its exit status and what it printed.
#include "base/process.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace wmsim {
namespace {

TEST(Process, ReturnsTheExitStatusAndBothOutputStreams) {
  const ProgramResult r = run_program({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_FALSE(r.succeeded());
  EXPECT_EQ(r.describe(), "exit status 3");
  EXPECT_EQ(r.output, "out\nerr\n");
  EXPECT_TRUE(run_program({"true"}).succeeded());
}

TEST(Process, GivesTheProgramNoInputAndSaysWhenItWasKilled) {
  EXPECT_EQ(run_program({"sh", "-c", "cat; echo done"}).output, "done\n");
  EXPECT_EQ(run_program({"sh", "-c", "kill -9 $$"}).describe(), "killed by signal 9");
}

TEST(Process, AProgramThatCannotStartIsAnError) {
  try {
    run_program({"wmsim-no-such-program"});
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot run wmsim-no-such-program"), std::string::npos) << e.what();
  }
  EXPECT_THROW(run_program({}), std::invalid_argument);
}

}  // namespace
}  // namespace wmsim
