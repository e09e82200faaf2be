// core/file_io.hpp: atomic writes leave no partial output, also when a
// terminating signal interrupts them.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>

#include "core/file_io.hpp"

namespace fs = std::filesystem;
using namespace bguard;

namespace {
fs::path fresh_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string(name) + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST(FileIo, StreamedWriteIsAtomic) {
  const fs::path d = fresh_dir("bguard_fileio");
  const std::string path = (d / "out.json").string();
  write_file_atomically(path, [](std::ostream& os) { os << "part one, " << "part two\n"; });
  EXPECT_EQ(read_file(path), "part one, part two\n");
  // A producer that throws leaves the previous file and no temporary.
  EXPECT_THROW(write_file_atomically(path, [](std::ostream& os) {
                 os << "half";
                 throw IoError("stop");
               }),
               IoError);
  EXPECT_EQ(read_file(path), "part one, part two\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 1);
  fs::remove_all(d);
}

TEST(FileIo, TerminatingSignalDuringAWriteRemovesTheTemporaryFile) {
  const fs::path d = fresh_dir("bguard_fileio_sig");
  const std::string path = (d / "mesh.json").string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    write_file_atomically(path, [](std::ostream& os) {
      os << std::string(1 << 20, 'x');
      os.flush();
      ::raise(SIGTERM);  // e.g. `timeout` or Ctrl-C while a large mesh is written
    });
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 0) << "a temporary file was left";
  fs::remove_all(d);
}
