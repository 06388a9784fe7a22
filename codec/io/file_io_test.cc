#include "codec/io/file_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "codec/io/byte_source.h"

namespace vdpm {
namespace {

// A fresh directory, removed with everything in it at the end of the test.
class FileIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/vdpm_file_io_XXXXXX";
    ASSERT_NE(::mkdtemp(name), nullptr);
    dir_ = name;
  }
  void TearDown() override { ASSERT_EQ(std::system(("rm -rf '" + dir_ + "'").c_str()), 0); }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  static std::string Contents(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  static void Put(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    DIR* d = ::opendir(dir_.c_str());
    while (dirent* e = ::readdir(d))
      if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") names.push_back(e->d_name);
    ::closedir(d);
    std::sort(names.begin(), names.end());
    return names;
  }
  static mode_t Type(const std::string& path) {
    struct stat st;
    return ::lstat(path.c_str(), &st) == 0 ? st.st_mode & S_IFMT : 0;
  }
  std::string dir_;
};

const std::vector<uint8_t> kBytes = {'n', 'e', 'w'};

TEST_F(FileIoTest, ADirectoryAsInputIsAnErrorNotAnException) {
  auto bytes = ReadFileBytes(dir_);
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.status().message(), "cannot read " + dir_ + ": Is a directory");
  auto source = FileSource::Open(dir_);
  ASSERT_FALSE(source.ok());
  EXPECT_EQ(source.status().message(), "cannot read " + dir_ + ": Is a directory");
  EXPECT_EQ(ReadFileBytes(Path("none")).status().message(), "cannot open " + Path("none") + ": No such file or directory");
}

TEST_F(FileIoTest, WritesANewFileAndReplacesARegularOneLeavingNoTemporary) {
  ASSERT_TRUE(WriteOutputFile(Path("out"), kBytes).ok());
  EXPECT_EQ(Contents(Path("out")), "new");
  Put(Path("old"), "a longer old text");
  ASSERT_TRUE(WriteOutputFile(Path("old"), kBytes).ok());
  EXPECT_EQ(Contents(Path("old")), "new");
  EXPECT_EQ(Names(), (std::vector<std::string>{"old", "out"}));
}

TEST_F(FileIoTest, RefusesADirectoryAndASymbolicLinkToAFile) {
  ASSERT_EQ(::mkdir(Path("d").c_str(), 0755), 0);
  EXPECT_EQ(WriteOutputFile(Path("d"), kBytes).message(), "cannot write " + Path("d") + ": is a directory");
  Put(Path("target"), "precious");
  ASSERT_EQ(::symlink("target", Path("link").c_str()), 0);
  Status st = WriteOutputFile(Path("link"), kBytes);
  EXPECT_NE(st.message().find("is a symbolic link"), std::string::npos) << st.message();
  EXPECT_EQ(Type(Path("link")), S_IFLNK);
  EXPECT_EQ(Contents(Path("target")), "precious");
  EXPECT_EQ(Names(), (std::vector<std::string>{"d", "link", "target"}));
}

TEST_F(FileIoTest, WritesACharacterDeviceOrAFifoDirectlyWithoutReplacingIt) {
  ASSERT_TRUE(WriteOutputFile("/dev/null", kBytes).ok());
  EXPECT_EQ(Type("/dev/null"), S_IFCHR);
  ASSERT_EQ(::mkfifo(Path("fifo").c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = Contents(Path("fifo")); });
  Status st = WriteOutputFile(Path("fifo"), kBytes);
  reader.join();
  EXPECT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(received, "new");
  EXPECT_EQ(Type(Path("fifo")), S_IFIFO);
  // A device that fails the write: the error, and the device stays.
  Status full = WriteOutputFile("/dev/full", kBytes);
  EXPECT_EQ(full.message(), "cannot write /dev/full: No space left on device");
  EXPECT_EQ(Type("/dev/full"), S_IFCHR);
}

TEST_F(FileIoTest, RefusesAnOutputThatIsTheInputByDeviceAndInode) {
  Put(Path("in.off"), "input");
  ASSERT_EQ(::link(Path("in.off").c_str(), Path("hard.off").c_str()), 0);
  for (const std::string& out : {Path("in.off"), Path("hard.off"), dir_ + "/./in.off"}) {
    Status st = CheckOutputPath(out, {Path("in.off")});
    EXPECT_EQ(st.message(), "cannot write " + out + ": it is the input " + Path("in.off"));
  }
  EXPECT_TRUE(CheckOutputPath(Path("other"), {Path("in.off")}).ok());
  EXPECT_TRUE(CheckOutputPath("/dev/null", {"/dev/null"}).ok());  // devices are shared, not destroyed
  EXPECT_FALSE(CheckOutputPath(dir_, {}).ok());
  EXPECT_EQ(Contents(Path("in.off")), "input");
}

TEST_F(FileIoTest, TemporaryNamesAreUnpredictableSoAPlantedLinkIsNotWrittenThrough) {
  // The old name, OUT.tmp-PID, planted as a link to a victim file.
  Put(Path("victim"), "precious");
  ASSERT_EQ(::symlink("victim", Path("out.tmp-" + std::to_string(::getpid())).c_str()), 0);
  auto a = TemporaryFile::CreateBeside(Path("out"));
  auto b = TemporaryFile::CreateBeside(Path("out"));
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NE(a->path(), b->path());
  EXPECT_EQ(a->path().rfind(Path("out.tmp-"), 0), 0u);
  EXPECT_EQ(Type(a->path()), S_IFREG);
  ASSERT_TRUE(WriteOutputFile(Path("out"), kBytes).ok());
  EXPECT_EQ(Contents(Path("victim")), "precious");
  EXPECT_EQ(Contents(Path("out")), "new");
  const std::string a_path = a->path();
  { TemporaryFile gone = std::move(a.value()); }
  EXPECT_EQ(Type(a_path), 0u);  // removed when destroyed
}

// SIGINT or SIGTERM while a temporary file exists: it is removed, and the
// process still dies of the signal.
TEST_F(FileIoTest, SignalRemovesTheTemporaryFile) {
  for (int sig : {SIGINT, SIGTERM}) {
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      RemoveTemporaryFilesOnSignal();
      auto file = TemporaryFile::CreateBeside(Path("out"));
      if (!file.ok()) ::_exit(2);
      const std::string line = file->path() + "\n";
      if (::write(pipe_fds[1], line.data(), line.size()) != static_cast<ssize_t>(line.size())) ::_exit(2);
      for (;;) ::pause();
    }
    ::close(pipe_fds[1]);
    std::string path;
    char c;
    while (::read(pipe_fds[0], &c, 1) == 1 && c != '\n') path += c;
    ::close(pipe_fds[0]);
    ASSERT_FALSE(path.empty());
    EXPECT_EQ(Type(path), S_IFREG);
    ::kill(child, sig);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_EQ(Type(path), 0u) << path;
  }
  EXPECT_TRUE(Names().empty());
}

}  // namespace
}  // namespace vdpm
