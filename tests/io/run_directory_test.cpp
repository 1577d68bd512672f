// Tests of io/atomic_file and io/run_directory: exclusive temporary files (a planted symlink is
// never written through), the system's reason on a full disk, stale temporaries of killed
// processes, in-place growing files, the output directory's lock and manifest.
#include "io/run_directory.h"

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "geometry/exceptions.h"
#include "io/atomic_file.h"
#include "tests/support/temp_dir_test.h"

namespace bubbles::io {
namespace {

namespace fs = std::filesystem;

class RunDirectoryTest : public bubbles::testing::TempDirTest {};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

TEST_F(RunDirectoryTest, PlantedSymlinksAtTemporaryNamesAreNeverWrittenThrough) {
  const std::string target = file("precious.txt");
  put(target, "keep me");
  const std::string path = file("bubbles.pvd");
  // The next temporary names this process will use (pid and a counter): all planted.
  const std::string probe = temporary_name_for(path);
  const std::size_t dash = probe.rfind('-');
  const int next = std::stoi(probe.substr(dash + 1)) + 1;
  for (int k = next; k < next + 5; ++k) {
    fs::create_symlink(target, probe.substr(0, dash + 1) + std::to_string(k));
  }
  write_file_atomically(path, "new content");
  EXPECT_EQ(slurp(target), "keep me");
  EXPECT_EQ(slurp(path), "new content");
  EXPECT_FALSE(fs::is_symlink(path));
}

TEST_F(RunDirectoryTest, TheTargetIsReplacedNotFollowedWhenItIsASymlink) {
  const std::string target = file("precious.txt");
  put(target, "keep me");
  const std::string path = file("summary.csv");
  fs::create_symlink(target, path);
  write_file_atomically(path, "a,b\n");
  EXPECT_EQ(slurp(target), "keep me");
  EXPECT_FALSE(fs::is_symlink(path));
  EXPECT_EQ(slurp(path), "a,b\n");
}

TEST_F(RunDirectoryTest, AFullDiskGivesTheSystemsReasonAndLeavesNoFile) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  const fs::path mnt = dir_ / "small";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  }
  const std::string path = (mnt / "bubbles_00001.ply").string();
  try {
    write_file_atomically(path, std::string(1 << 20, 'x'));
    ADD_FAILURE() << "a 1 MiB write into 64 KiB succeeded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::size_t left = 0;
  for (const auto& entry : fs::directory_iterator(mnt)) {
    ADD_FAILURE() << "left behind: " << entry.path();
    ++left;
  }
  EXPECT_EQ(left, 0u);
  ::umount(mnt.c_str());
}

TEST_F(RunDirectoryTest, StaleTemporariesOfDeadProcessesAreRemovedOthersKept) {
  // A pid that cannot be running: above the kernel's pid_max (at most 2^22).
  put(dir_ / ("bubbles_00003.vtp" + std::string(kTemporaryMarker) + "99999999-0"), "partial");
  const std::string mine = temporary_name_for(file("live.ply"));
  put(mine, "in progress");
  put(dir_ / "notes.tmp-1-2", "a user's file");
  EXPECT_EQ(remove_stale_temporaries(dir_.string()), 1);
  EXPECT_TRUE(fs::exists(mine));
  EXPECT_TRUE(fs::exists(dir_ / "notes.tmp-1-2"));
}

TEST_F(RunDirectoryTest, GrowingFileAppendsAndRewritesItsTail) {
  GrowingFile f(file("series.pvd"), "<a>\n</a>\n");
  f.rewrite_from(4, "<b/>\n</a>\n");
  f.rewrite_from(9, "<c/>\n</a>\n");
  EXPECT_EQ(slurp(file("series.pvd")), "<a>\n<b/>\n<c/>\n</a>\n");
  f.rewrite_from(4, "</a>\n");  // shorter: the rest is cut
  EXPECT_EQ(slurp(file("series.pvd")), "<a>\n</a>\n");
  f.append("x");
  EXPECT_EQ(f.size(), 10u);
  EXPECT_THROW(f.rewrite_from(11, "y"), InvalidInput);
}

TEST_F(RunDirectoryTest, ASecondRunIsRefusedNamingTheHolder) {
  const fs::path out = dir_ / "out";
  RunDirectory first(out);
  try {
    RunDirectory second(out);
    ADD_FAILURE() << "a second run took a held directory";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("in use by another bubbles run"), std::string::npos) << m;
    EXPECT_NE(m.find("pid " + std::to_string(::getpid())), std::string::npos) << m;
    EXPECT_NE(m.find(out.string()), std::string::npos) << m;
  }
}

TEST_F(RunDirectoryTest, ARerunRemovesExactlyTheEarlierRunsFiles) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  put(out / "notes.txt", "mine");
  {
    RunDirectory run(out);
    for (const char* name : {"bubbles_00000.ply", "bubbles_00010.ply", "tube_0_3.vtp"}) {
      put(run.file(name), "data");
    }
    run.file("never_written.ply");  // listed before it exists: removing it is harmless
    put(out / "added_by_hand.txt", "also mine");
  }
  RunDirectory rerun(out);
  EXPECT_EQ(rerun.removed_files(), 3);
  EXPECT_FALSE(fs::exists(out / "bubbles_00000.ply"));
  EXPECT_FALSE(fs::exists(out / "tube_0_3.vtp"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "added_by_hand.txt"));
  EXPECT_THROW(rerun.file("../escape.ply"), InvalidInput);
  EXPECT_THROW(rerun.file("sub/x.ply"), InvalidInput);
}

TEST_F(RunDirectoryTest, AManifestNamingFilesOutsideTheDirectoryIsIgnored) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  put(dir_ / "outside.txt", "keep");
  put(out / ".bubbles-manifest", "# planted\n../outside.txt\n/etc/hostname\n");
  RunDirectory run(out);
  EXPECT_EQ(run.removed_files(), 0);
  EXPECT_TRUE(fs::exists(dir_ / "outside.txt"));
}

TEST_F(RunDirectoryTest, AFileNoRunWroteIsNeverReplaced) {
  const fs::path out = dir_ / "out";
  fs::create_directories(out);
  put(out / "summary.csv", "mine");                     // a user's file
  put(out / "bubbles_00000.ply", "from an older run");  // a run's from before manifests
  fs::create_symlink(dir_ / "elsewhere", out / "events.jsonl");
  RunDirectory run(out);
  for (const char* name : {"summary.csv", "bubbles_00000.ply", "events.jsonl"}) {
    try {
      run.file(name);
      FAIL() << name << " was handed out for writing";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("no earlier bubbles run wrote it"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(slurp(out / "summary.csv"), "mine");
  EXPECT_EQ(slurp(out / "bubbles_00000.ply"), "from an older run");
  // Names the run itself recorded can be asked for again (a file rewritten in place).
  const std::string pvd = run.file("bubbles.pvd");
  put(pvd, "x");
  EXPECT_EQ(run.file("bubbles.pvd"), pvd);
}

TEST_F(RunDirectoryTest, AnOutputPathThatIsAFileIsRefused) {
  put(dir_ / "plain", "x");
  EXPECT_THROW(RunDirectory((dir_ / "plain")), IoError);
}

}  // namespace
}  // namespace bubbles::io
