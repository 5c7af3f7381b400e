// Nothing lost, nothing silently wrong in what the app writes (issue #37, src/app/output.h):
// failed writes exit 4 and leave no half file that looks whole; the tool never deletes or
// overwrites what it did not write; an input is never an output.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "src/app/output.h"
#include "tests/test_util.h"

namespace ahc::app {
namespace {

namespace fs = std::filesystem;
using testing::Shell;
using testing::Slurp;

const std::string kAhc = std::string(AHC_BINARY_DIR) + "/bin/ahc";
const std::string kScenarios = std::string(AHC_SOURCE_DIR) + "/models/scenarios/";

fs::path Fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("ahc_output_test_" + name);
  fs::remove_all(p);
  return p;
}

// A full disk, without root: the shell's file-size limit (ulimit -f, 1 KiB blocks) with SIGXFSZ
// ignored, so that a write past it fails with EFBIG as a full disk's fails with ENOSPC.
std::string Limited(int kib, const std::string& command) {
  return "bash -c 'trap \"\" XFSZ; ulimit -f " + std::to_string(kib) + "; " + command + "'";
}

TEST(Output, AFullDiskExitsFourAndLeavesNoHalfResult) {
  const fs::path out = Fresh("full");
  std::string log;
  // 60 s of the default scenario: its time series is ~6 MB; 256 KiB fit.
  const int rc = Shell(Limited(256, kAhc + " run " + kScenarios + "default.yaml --out " +
                                        out.string() + " --no-render --no-report"), &log);
  EXPECT_EQ(rc, 4) << log;
  EXPECT_NE(log.find("cannot write \"" + (out / "timeseries.csv.partial").string() + "\""),
            std::string::npos) << log;
  EXPECT_NE(log.find("File too large"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(out / "timeseries.csv.partial"));
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
  // A prediction and a study into a full device.
  const fs::path record = Fresh("record.csv");
  {
    std::ofstream r(record);
    r << "t,z\n";
    for (int i = 0; i <= 3000; ++i) r << 0.1 * i << "," << 0.2 * std::sin(0.1 * i) << "\n";
  }
  EXPECT_EQ(Shell(kAhc + " predict --input " + record.string() + " --horizon 0.5 --out /dev/full",
                  &log), 4) << log;
  EXPECT_NE(log.find("cannot write \"/dev/full\""), std::string::npos) << log;
  const fs::path study = Fresh("full_study");
  EXPECT_EQ(Shell(Limited(8, kAhc + " study double-integrator --out " + study.string() +
                                 " --no-plots"), &log), 4) << log;
  EXPECT_FALSE(fs::exists(study / "double_integrator.csv"));
  EXPECT_FALSE(fs::exists(study / "double_integrator.json"));
}

TEST(Output, AFolderThatCannotBeWrittenExitsFour) {
  std::string log;
  // /sys refuses new entries even to root (a read-only folder whatever the user).
  EXPECT_EQ(Shell(kAhc + " run " + kScenarios + "default.yaml --out /sys/ahc_output_test "
                  "--no-render --no-report", &log), 4) << log;
  EXPECT_NE(log.find("cannot write \"/sys/ahc_output_test\""), std::string::npos) << log;
  // --out naming a file, not a folder.
  const fs::path file = Fresh("a_file");
  std::ofstream(file) << "mine\n";
  EXPECT_EQ(Shell(kAhc + " run " + kScenarios + "default.yaml --out " + file.string() +
                  " --no-render --no-report", &log), 4) << log;
  EXPECT_EQ(Slurp(file), "mine\n");
}

// A folder the tool did not make is left as it is: a user's files beside it, a frames/ folder of
// their own, a model kept there; an earlier run's folder (its marker) has its stale outputs
// replaced.
TEST(Output, TheUsersFilesAreNeverDeletedOrOverwritten) {
  const fs::path dir = Fresh("users");
  fs::create_directories(dir / "frames");
  std::ofstream(dir / "frames" / "mine.png") << "a picture of mine";
  std::ofstream(dir / "notes.txt") << "notes";
  std::string log;
  EXPECT_EQ(Shell(kAhc + " run " + kScenarios + "default.yaml --out " + dir.string() +
                  " --no-render --no-report --set duration=1", &log), 4) << log;
  EXPECT_NE(log.find("holds files this tool did not write"), std::string::npos) << log;
  EXPECT_EQ(Slurp(dir / "frames" / "mine.png"), "a picture of mine");
  EXPECT_EQ(Slurp(dir / "notes.txt"), "notes");
  EXPECT_FALSE(fs::exists(dir / "timeseries.csv"));
  // The model kept in OUT/frames/, run with --out OUT: refused before anything is touched.
  const fs::path keep = Fresh("model_in_frames");
  fs::create_directories(keep / "frames");
  fs::copy(fs::path(AHC_SOURCE_DIR) / "models" / "ahc_scene.xml", keep / "frames" / "scene.xml");
  fs::copy(fs::path(AHC_SOURCE_DIR) / "models" / "rao", keep / "frames" / "rao");
  std::ofstream(keep / "run.yaml") << "model: frames/scene.xml\nduration: 1\n";
  EXPECT_NE(Shell("cd " + keep.string() + " && " + kAhc + " run run.yaml --out . --no-render "
                  "--no-report", &log), 0) << log;
  EXPECT_TRUE(fs::exists(keep / "frames" / "scene.xml"));
  // A run folder of the tool's own: rerun without frames, the earlier frames go.
  const fs::path run = Fresh("rerun");
  ASSERT_EQ(Shell(kAhc + " run " + kScenarios + "default.yaml --out " + run.string() +
                  " --no-report --set duration=1 --set render.fps=2", &log), 0) << log;
  ASSERT_TRUE(fs::exists(run / "frames" / "frame_00001.png"));
  EXPECT_TRUE(fs::exists(run / kRunMarker));
  ASSERT_EQ(Shell(kAhc + " run " + kScenarios + "default.yaml --out " + run.string() +
                  " --no-render --no-report --set duration=1", &log), 0) << log;
  EXPECT_FALSE(fs::exists(run / "frames"));
}

TEST(Output, AnInputIsNeverAnOutput) {
  const fs::path dir = Fresh("inputs");
  fs::create_directories(dir);
  std::string log;
  // study ideal reading DIR/ideal.csv into DIR (where it writes ideal.csv).
  std::ofstream(dir / "ideal.csv") << "t,z\n0,0\n1,0.1\n2,0\n3,-0.1\n4,0\n5,0.1\n6,0\n";
  const std::string before = Slurp(dir / "ideal.csv");
  EXPECT_EQ(Shell(kAhc + " study ideal --input " + (dir / "ideal.csv").string() + " --out " +
                  dir.string() + " --settle 0 --dt 0.5", &log), 2) << log;
  EXPECT_NE(log.find("the input"), std::string::npos) << log;
  EXPECT_EQ(Slurp(dir / "ideal.csv"), before);
  // predict --input r.json --out r.csv: its figures go to r.json, the input.
  std::ofstream(dir / "r.json") << Slurp(dir / "ideal.csv");
  EXPECT_EQ(Shell(kAhc + " predict --input " + (dir / "r.json").string() + " --horizon 0.5 "
                  "--out " + (dir / "r.csv").string(), &log), 2) << log;
  EXPECT_EQ(Slurp(dir / "r.json"), before);
}

// The writer itself: committed, the file is whole; dropped, nothing is left; a device is
// written in place.
TEST(Output, OutputFileIsWholeOrAbsent) {
  const fs::path dir = Fresh("writer");
  fs::create_directories(dir);
  {
    OutputFile f(dir / "a.txt");
    f.Printf("%d %s\n", 42, "lines");
    EXPECT_TRUE(fs::exists(dir / "a.txt.partial"));
    EXPECT_FALSE(fs::exists(dir / "a.txt"));
    f.Commit();
  }
  EXPECT_EQ(Slurp(dir / "a.txt"), "42 lines\n");
  EXPECT_FALSE(fs::exists(dir / "a.txt.partial"));
  {
    OutputFile f(dir / "b.txt");
    f.Write("half");
  }  // never committed
  EXPECT_FALSE(fs::exists(dir / "b.txt"));
  EXPECT_FALSE(fs::exists(dir / "b.txt.partial"));
  WriteOutputFile("/dev/null", "nothing");  // in place, no rename onto the device
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_THROW(WriteOutputFile("/dev/full", "x"), OutputError);
}

}  // namespace
}  // namespace ahc::app
