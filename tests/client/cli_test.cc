// The motionq binary against a real motionq-server on a loopback port with a fresh database:
// every command in text and JSON form, usage errors, and an unreachable server.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

#include "tests/client/cli_test_util.h"
#include "tests/client/svg_test_util.h"
#include "util/file.h"

namespace motionq::client::testing {
namespace {

using google::protobuf::Value;

// Labels for the sample clips in tests/data; 141_01 has no ASF of its own and borrows 07.asf.
constexpr char kLabels[] =
    "# clip\tcategory\tskeleton\n"
    "07_01.amc\twalk\n"
    "09_01.amc\trun\n"
    "131_07.amc\tjump\n"
    "141_01.amc\trun\t07.asf\n"
    "16_35.amc\trun\n";

// Copies the five sample clips (and their skeletons) this test relies on into `folder`, so
// that clips added to tests/data later change nothing here.
std::string CopySampleClips(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  for (const char* name : {"07.asf", "07_01.amc", "09.asf", "09_01.amc", "131.asf", "131_07.amc",
                           "141_01.amc", "16.asf", "16_35.amc"}) {
    std::filesystem::copy_file(TestDataPath(name), folder / name);
  }
  return folder.string();
}

std::vector<std::string> With(std::vector<std::string> args, const std::string& server) {
  args.push_back("--server");
  args.push_back(server);
  return args;
}

// One server holding the five sample clips, shared by the read-only tests below.
class CliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    server_ = new ServerProcess(dir_->path() / "motionq.db");
    std::ofstream(dir_->path() / "labels.tsv") << kLabels;
    const CliResult result = RunCli(With({"upload-dir", CopySampleClips(dir_->path() / "clips"),
                                          "--labels", (dir_->path() / "labels.tsv").string()},
                                         server_->address()));
    upload_dir_result_ = new CliResult(result);
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
    delete upload_dir_result_;
  }
  void SetUp() override { ASSERT_FALSE(server_->address().empty()); }

  static CliResult Run(std::vector<std::string> args) {
    return RunCli(With(std::move(args), server_->address()));
  }
  static Value RunJson(std::vector<std::string> args, int expected_exit = 0) {
    args.push_back("--json");
    const CliResult result = Run(args);
    EXPECT_EQ(result.exit_code, expected_exit) << result.err;
    return ParseJson(result.out);
  }

  static TempDir* dir_;
  static ServerProcess* server_;
  static CliResult* upload_dir_result_;
};

TempDir* CliTest::dir_ = nullptr;
ServerProcess* CliTest::server_ = nullptr;
CliResult* CliTest::upload_dir_result_ = nullptr;

TEST_F(CliTest, UploadDirUploadsEveryClipWithPlainProgressLinesAndASummary) {
  const CliResult& result = *upload_dir_result_;
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("[1/5] ok 07_01.amc: id 1, 316 frames\n"), std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("[4/5] ok 141_01.amc: id 4, 74 frames\n"), std::string::npos);
  EXPECT_NE(result.out.find("uploaded 5 of 5 clips (5 new, 0 already stored), 1391 frames"),
            std::string::npos)
      << result.out;
  EXPECT_EQ(result.out.find('\r'), std::string::npos) << "no redraws when not on a terminal";
}

TEST_F(CliTest, ListPrintsATableAndJsonWithEveryClip) {
  const CliResult table = Run({"list"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  ExpectMatchesGolden(table.out, "list.txt");

  const Value json = RunJson({"list", "--label", "run"});
  const auto& clips = Member(json, "clips").list_value().values();
  ASSERT_EQ(clips.size(), 3);
  EXPECT_EQ(Member(clips[0], "name").string_value(), "09_01.amc");
  EXPECT_EQ(Member(clips[0], "frames").number_value(), 148);
  EXPECT_EQ(Member(clips[1], "subject").string_value(), "141");
  EXPECT_EQ(Member(json, "next_page_token").string_value(), "");

  // --limit pages on the client side and hands out the token for the rest.
  const Value first = RunJson({"list", "--limit", "2"});
  ASSERT_EQ(Member(first, "clips").list_value().values_size(), 2);
  const std::string token = Member(first, "next_page_token").string_value();
  ASSERT_FALSE(token.empty());
  const Value rest = RunJson({"list", "--limit", "0", "--page-token", token});
  ASSERT_EQ(Member(rest, "clips").list_value().values_size(), 3);
  EXPECT_EQ(Member(Member(rest, "clips").list_value().values(0), "id").number_value(), 3);
}

TEST_F(CliTest, GetShowsOneClipAndNotFoundExitsWithItsCode) {
  const CliResult text = Run({"get", "1"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("name       07_01.amc\n"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("label      walk\n"), std::string::npos);
  EXPECT_NE(text.out.find("frames     316 at 120 fps (2.63 s)\n"), std::string::npos);

  const Value json = RunJson({"get", "1"});
  EXPECT_EQ(Member(json, "id").number_value(), 1);
  EXPECT_EQ(Member(json, "label").string_value(), "walk");
  double windows = 0, fractions = 0;
  for (const Value& run : Member(json, "symbols").list_value().values()) {
    windows += Member(run, "length").number_value();
  }
  for (const auto& [name, fraction] : Member(json, "histogram").struct_value().fields()) {
    fractions += fraction.number_value();
  }
  EXPECT_EQ(Member(json, "histogram").struct_value().fields_size(), 8);
  EXPECT_EQ(windows, Member(json, "windows").number_value());
  EXPECT_GT(windows, 0);
  EXPECT_NEAR(fractions, 1.0, 1e-9);

  const CliResult missing = Run({"get", "999"});
  EXPECT_EQ(missing.exit_code, 15);  // 10 + NOT_FOUND
  EXPECT_NE(missing.err.find("NOT_FOUND"), std::string::npos) << missing.err;
  const Value error = RunJson({"get", "999"}, 15);
  EXPECT_EQ(Member(Member(error, "error"), "code").string_value(), "NOT_FOUND");
}

TEST_F(CliTest, SearchByIdPrintsARankedTable) {
  const CliResult result = Run({"search", "--id", "2", "-k", "4"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  ExpectMatchesGolden(result.out, "search_id2_k4.txt");

  const Value json = RunJson({"search", "--id", "2", "-k", "4", "--metric", "l1"});
  EXPECT_EQ(Member(json, "metric").string_value(), "l1");
  const auto& hits = Member(json, "hits").list_value().values();
  ASSERT_EQ(hits.size(), 4);
  for (int i = 0; i < hits.size(); ++i) {
    EXPECT_EQ(Member(hits[i], "rank").number_value(), i + 1);
    EXPECT_NE(Member(hits[i], "id").number_value(), 2) << "the query is excluded by default";
    if (i > 0) {
      EXPECT_GE(Member(hits[i], "distance").number_value(),
                Member(hits[i - 1], "distance").number_value());
    }
  }
  // With --include-self the query itself is a hit at distance 0 (ties go to the lower id).
  const Value with_self = RunJson({"search", "--id", "2", "--include-self", "-k", "5"});
  bool found_self = false;
  for (const Value& hit : Member(with_self, "hits").list_value().values()) {
    if (Member(hit, "id").number_value() == 2) {
      found_self = true;
      EXPECT_EQ(Member(hit, "distance").number_value(), 0);
    }
  }
  EXPECT_TRUE(found_self);
}

TEST_F(CliTest, SearchReRanksWhenAsked) {
  const Value json = RunJson({"search", "--id", "3", "-k", "3", "--rerank", "dtw-symbols"});
  EXPECT_EQ(Member(json, "rerank").string_value(), "dtw-symbols");
  EXPECT_EQ(Member(json, "hits").list_value().values_size(), 3);
  const Value plain = RunJson({"search", "--id", "3", "-k", "3"});
  EXPECT_EQ(Member(plain, "rerank").string_value(), "dtw-features");
  EXPECT_EQ(Member(plain, "metric").string_value(), "chi-square");
}

TEST_F(CliTest, OldSpellingsOfTheMetricAndTheCandidateCountAreAccepted) {
  const Value json =
      RunJson({"search", "--id", "3", "-k", "3", "--metric", "chi2", "--candidates", "4"});
  EXPECT_EQ(Member(json, "metric").string_value(), "chi-square");
  EXPECT_EQ(Member(json, "hits").list_value().values_size(), 3);
}

TEST_F(CliTest, SearchByExampleFindsTheStoredCopyFirstAtDistanceZero) {
  const Value json = RunJson(
      {"search", "--asf", TestDataPath("131.asf"), "--amc", TestDataPath("131_07.amc"), "-k", "3"});
  const auto& hits = Member(json, "hits").list_value().values();
  ASSERT_EQ(hits.size(), 3);
  EXPECT_EQ(Member(hits[0], "id").number_value(), 3);
  EXPECT_EQ(Member(hits[0], "name").string_value(), "131_07.amc");
  EXPECT_EQ(Member(hits[0], "label").string_value(), "jump");
  EXPECT_NEAR(Member(hits[0], "distance").number_value(), 0, 1e-12);
  // Nothing was stored by the search.
  EXPECT_EQ(Member(RunJson({"stats"}), "clips").number_value(), 5);

  const Value filtered = RunJson({"search", "--asf", TestDataPath("131.asf"), "--amc",
                                  TestDataPath("131_07.amc"), "--label", "run"});
  for (const Value& hit : Member(filtered, "hits").list_value().values()) {
    EXPECT_EQ(Member(hit, "label").string_value(), "run");
  }
  EXPECT_EQ(Member(filtered, "hits").list_value().values_size(), 3);
}

TEST_F(CliTest, FindLocatesAPartOfAClipAndCountsItsMatchesInOneClip) {
  // 1-3 s of 131_07.amc (clip 3): found first in itself, at exactly that place.
  const Value json = RunJson({"find", "--id", "3", "--from", "1", "--to", "3", "-k", "5"});
  const auto& matches = Member(json, "matches").list_value().values();
  ASSERT_EQ(matches.size(), 5);
  EXPECT_EQ(Member(matches[0], "id").number_value(), 3);
  EXPECT_EQ(Member(matches[0], "name").string_value(), "131_07.amc");
  EXPECT_EQ(Member(matches[0], "start_seconds").number_value(), 1.0);
  EXPECT_EQ(Member(matches[0], "end_seconds").number_value(), 3.0);
  EXPECT_EQ(Member(matches[0], "start_frame").number_value(), 120);
  EXPECT_EQ(Member(matches[0], "end_frame").number_value(), 359);
  EXPECT_EQ(Member(matches[0], "distance").number_value(), 0);
  for (std::size_t r = 1; r < 5; ++r) {
    EXPECT_GE(Member(matches[r], "distance").number_value(),
              Member(matches[r - 1], "distance").number_value());
  }

  // --clip: that clip only, its matches counted in time order and drawn on its timeline.
  const std::string svg = (dir_->path() / "find.svg").string();
  const CliResult text = Run({"find", "--id", "3", "--from", "1", "--to", "3", "--clip", "3",
                              "--per-clip", "3", "--max-distance", "100", "--svg", svg});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("3 repetitions in clip 3: "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("1.00-3.00 s"), std::string::npos) << text.out;
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const auto clips = FindByClass(doc.RootElement(), "g", "clip");
  ASSERT_EQ(clips.size(), 1u);
  EXPECT_EQ(FindByClass(clips[0], "g", "mark").size(), 3u);
  EXPECT_FALSE(FindByClass(clips[0], "rect", "run").empty());

  // Without --max-distance the count stops at the first jump in distance (more than 1.5x).
  const Value all = RunJson(
      {"find", "--id", "3", "--from", "1", "--to", "3", "--clip", "3", "--max-distance", "100"});
  const auto& every = Member(all, "matches").list_value().values();
  std::size_t expected = every.size();
  for (int i = 1; i < every.size(); ++i) {
    const double before = Member(every[i - 1], "distance").number_value();
    if (before > 0 && Member(every[i], "distance").number_value() > 1.5 * before) {
      expected = i;
      break;
    }
  }
  const Value cut = RunJson({"find", "--id", "3", "--from", "1", "--to", "3", "--clip", "3"});
  EXPECT_EQ(Member(cut, "repetitions").number_value(), expected);
  EXPECT_EQ(Member(cut, "matches").list_value().values_size(), expected);

  // A range past the clip's end is the server's INVALID_ARGUMENT; --from with an example is a
  // usage error.
  const CliResult past = Run({"find", "--id", "3", "--from", "1", "--to", "60"});
  EXPECT_EQ(past.exit_code, 10 + 3) << past.err;
  EXPECT_NE(past.err.find("to_seconds (60 s) is past the clip's end"), std::string::npos)
      << past.err;
  EXPECT_EQ(Run({"find", "--asf", TestDataPath("131.asf"), "--amc", TestDataPath("131_07.amc"),
                 "--from", "1"})
                .exit_code,
            2);
}

TEST_F(CliTest, PlotPosesDrawsStickFiguresInBothViewsWithTheBodyPartsColours) {
  const std::string svg = (dir_->path() / "poses.svg").string();
  const Value plotted = RunJson({"plot", "3", "--out", svg, "--poses", "5"});
  EXPECT_EQ(Member(plotted, "poses").number_value(), 5);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const auto poses = FindByClass(doc.RootElement(), "g", "pose");
  ASSERT_EQ(poses.size(), 10u);
  std::set<std::string> parts;
  const std::size_t bones = FindByClass(poses[0], "line", "bone").size();
  EXPECT_GT(bones, 20u);  // CMU's skeleton: 30 rig joints and tips
  for (const auto* pose : poses) {
    EXPECT_EQ(FindByClass(pose, "line", "bone").size(), bones);
    for (const auto* bone : FindByClass(pose, "line", "bone"))
      parts.insert(bone->Attribute("data-part"));
  }
  EXPECT_EQ(parts, (std::set<std::string>{"torso", "arms", "legs"}));
  EXPECT_EQ(Run({"plot", "3", "--out", svg, "--poses", "65"}).exit_code, 2);
}

TEST_F(CliTest, SearchSvgDrawsPosesOfTheQueryAndOfEachHit) {
  const std::string svg = (dir_->path() / "search_poses.svg").string();
  const CliResult result = Run({"search", "--id", "1", "-k", "2", "--svg", svg});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const auto panels = FindByClass(doc.RootElement(), "g", "histogram");
  ASSERT_EQ(panels.size(), 3u);
  for (const auto* panel : panels) EXPECT_EQ(FindByClass(panel, "g", "pose").size(), 4u);

  // An example query is not stored: its poses come with the search's answer.
  const CliResult by_example = Run({"search", "--asf", TestDataPath("07.asf"), "--amc",
                                    TestDataPath("07_01.amc"), "-k", "1", "--svg", svg});
  ASSERT_EQ(by_example.exit_code, 0) << by_example.err;
  tinyxml2::XMLDocument example_doc;
  ASSERT_EQ(example_doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS);
  const auto example_panels = FindByClass(example_doc.RootElement(), "g", "histogram");
  ASSERT_EQ(example_panels.size(), 2u);
  EXPECT_EQ(FindByClass(example_panels[0], "g", "pose").size(), 4u);
}

TEST_F(CliTest, PlotMarksTheClipsMatchesFromASavedFindResult) {
  const CliResult find =
      Run({"find", "--id", "3", "--from", "1", "--to", "3", "-k", "5", "--json"});
  ASSERT_EQ(find.exit_code, 0) << find.err;
  const Value found = ParseJson(find.out);
  std::vector<std::pair<double, double>> in_clip3;
  for (const Value& match : Member(found, "matches").list_value().values()) {
    if (Member(match, "id").number_value() == 3) {
      in_clip3.emplace_back(Member(match, "start_seconds").number_value(),
                            Member(match, "end_seconds").number_value());
    }
  }
  ASSERT_FALSE(in_clip3.empty());
  const std::filesystem::path matches = dir_->path() / "find.json";
  ASSERT_TRUE(WriteFile(matches.string(), find.out).ok());

  const std::string svg = (dir_->path() / "marked.svg").string();
  const Value plotted = RunJson({"plot", "3", "--out", svg, "--matches", matches.string()});
  EXPECT_EQ(Member(plotted, "marks").number_value(), in_clip3.size());
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const auto marks = FindByClass(doc.RootElement(), "g", "mark");
  ASSERT_EQ(marks.size(), in_clip3.size());
  for (std::size_t i = 0; i < marks.size(); ++i) {
    EXPECT_NEAR(marks[i]->DoubleAttribute("data-start"), in_clip3[i].first, 5e-4);
    EXPECT_NEAR(marks[i]->DoubleAttribute("data-end"), in_clip3[i].second, 5e-4);
  }

  // A file that is not a find result is refused, naming it; no picture is written.
  const std::filesystem::path bad = dir_->path() / "bad.json";
  ASSERT_TRUE(WriteFile(bad.string(), "{\"matches\": [{\"id\": 3}]}").ok());
  const std::string unwritten = (dir_->path() / "unwritten.svg").string();
  const CliResult refused = Run({"plot", "3", "--out", unwritten, "--matches", bad.string()});
  EXPECT_EQ(refused.exit_code, 10 + 3) << refused.err;
  EXPECT_NE(
      refused.err.find(bad.string() + ": expected the output of motionq find --json: match 1"),
      std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(unwritten));
}

TEST_F(CliTest, SearchSvgHasTheQueryPanelAndOnePanelPerHit) {
  const std::string svg = (dir_->path() / "search.svg").string();
  const CliResult result = Run({"search", "--id", "1", "-k", "3", "--svg", svg});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const auto panels = FindByClass(doc.RootElement(), "g", "histogram");
  ASSERT_EQ(panels.size(), 4u);
  for (const auto* panel : panels) EXPECT_EQ(FindByClass(panel, "rect", "bar").size(), 8u);
}

TEST_F(CliTest, PlotDrawsOneSegmentPerRunAndOneBarPerSymbol) {
  const Value clip = RunJson({"get", "3"});
  const auto& runs = Member(clip, "symbols").list_value().values();
  const std::string svg = (dir_->path() / "clip3.svg").string();
  const Value plotted = RunJson({"plot", "3", "--out", svg});
  EXPECT_EQ(Member(plotted, "runs").number_value(), runs.size());

  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const auto segments = FindByClass(doc.RootElement(), "rect", "run");
  ASSERT_EQ(segments.size(), static_cast<std::size_t>(runs.size()));
  for (int i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(segments[i]->Attribute("data-symbol"), Member(runs[i], "symbol").string_value());
    EXPECT_EQ(segments[i]->UnsignedAttribute("data-windows"),
              Member(runs[i], "length").number_value());
  }
  const auto bars = FindByClass(doc.RootElement(), "rect", "bar");
  ASSERT_EQ(bars.size(), 8u);
  for (const auto* bar : bars) {
    EXPECT_NEAR(bar->DoubleAttribute("data-fraction"),
                Member(Member(clip, "histogram"), bar->Attribute("data-symbol")).number_value(),
                1e-6);
  }
  EXPECT_STREQ(FindByClass(doc.RootElement(), "text", "title")[0]->GetText(), "131_07.amc");
}

TEST_F(CliTest, StatsAndHealth) {
  const Value stats = RunJson({"stats"});
  EXPECT_EQ(Member(stats, "clips").number_value(), 5);
  EXPECT_EQ(Member(stats, "frames").number_value(), 1391);
  EXPECT_EQ(Member(stats, "skeletons").number_value(), 4);
  EXPECT_GT(Member(stats, "database_bytes").number_value(), 0);
  EXPECT_GT(Member(Member(stats, "codebook"), "stride_seconds").number_value(), 0);
  const CliResult text = Run({"stats"});
  EXPECT_NE(text.out.find("clips            5\n"), std::string::npos) << text.out;

  const CliResult health = Run({"health"});
  EXPECT_EQ(health.exit_code, 0) << health.err;
  EXPECT_EQ(health.out, "SERVING\n");
  EXPECT_EQ(
      Member(RunJson({"health", "--service", "motionq.v1.QueryService"}), "status").string_value(),
      "SERVING");
  // An unknown service is NOT_FOUND in the health protocol.
  EXPECT_EQ(Run({"health", "--service", "no.such.Service"}).exit_code, 15);
  // The server address may also come from the environment, and --server may precede the command.
  const CliResult from_env = RunCli({"health"}, {{"MOTIONQ_SERVER", server_->address()}});
  EXPECT_EQ(from_env.exit_code, 0) << from_env.err;
  // A token rides along on every call (this server does not ask for one).
  EXPECT_EQ(Run({"health", "--token", "secret-token"}).exit_code, 0);
  const CliResult before = RunCli({"--server", server_->address(), "--json", "health"});
  EXPECT_EQ(before.out, "{\"status\":\"SERVING\"}\n");
}

// Commands that change the database get a server of their own.
class CliMutationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<ServerProcess>(dir_.path() / "motionq.db");
    ASSERT_FALSE(server_->address().empty());
  }
  CliResult Run(std::vector<std::string> args) {
    return RunCli(With(std::move(args), server_->address()));
  }

  TempDir dir_;
  std::unique_ptr<ServerProcess> server_;
};

TEST_F(CliMutationTest, UploadPrintsIdFramesAndSymbolsAndIsIdempotent) {
  const std::vector<std::string> upload = {"upload",
                                           "--asf",
                                           TestDataPath("09.asf"),
                                           "--amc",
                                           TestDataPath("09_01.amc"),
                                           "--label",
                                           "run",
                                           "--subject",
                                           "9",
                                           "--tag",
                                           "session=week-3"};
  const CliResult text = Run(upload);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_EQ(text.out.substr(0, 27), "id         1 (new)\nname    ") << text.out;
  EXPECT_NE(text.out.find("frames     148 (1.23 s)\n"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("symbols    "), std::string::npos);

  std::vector<std::string> again = upload;
  again.push_back("--json");
  const CliResult json_result = Run(again);
  ASSERT_EQ(json_result.exit_code, 0) << json_result.err;
  const Value json = ParseJson(json_result.out);
  EXPECT_EQ(Member(json, "id").number_value(), 1);
  EXPECT_FALSE(Member(json, "created").bool_value());
  EXPECT_EQ(Member(json, "name").string_value(), "09_01.amc");
  EXPECT_EQ(Member(json, "frames").number_value(), 148);
  ASSERT_GT(Member(json, "symbols").list_value().values_size(), 0);
  const Value& first_run = Member(json, "symbols").list_value().values(0);
  EXPECT_FALSE(Member(first_run, "symbol").string_value().empty());
  EXPECT_GE(Member(first_run, "length").number_value(), 1);

  const Value clip = ParseJson(Run({"get", "1", "--json"}).out);
  EXPECT_EQ(Member(Member(clip, "tags"), "session").string_value(), "week-3");
  EXPECT_EQ(Member(clip, "subject").string_value(), "9");
}

TEST_F(CliMutationTest, UploadOfABadClipIsRejectedWithTheServersReason) {
  const std::filesystem::path bad = dir_.path() / "bad.amc";
  std::ofstream(bad) << ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 1 2 3\n";
  const CliResult result = Run({"upload", "--asf", TestDataPath("07.asf"), "--amc", bad.string()});
  EXPECT_EQ(result.exit_code, 13) << result.err;  // 10 + INVALID_ARGUMENT
  EXPECT_NE(result.err.find("INVALID_ARGUMENT"), std::string::npos) << result.err;
  const CliResult missing =
      Run({"upload", "--asf", TestDataPath("07.asf"), "--amc", "/nonexistent/x.amc"});
  EXPECT_EQ(missing.exit_code, 15) << missing.err;
  EXPECT_NE(missing.err.find("/nonexistent/x.amc"), std::string::npos) << missing.err;
  EXPECT_EQ(
      ParseJson(Run({"stats", "--json"}).out).struct_value().fields().at("clips").number_value(),
      0);
}

TEST_F(CliMutationTest, BvhUploadSearchAndListingGoThroughTheBvhFlag) {
  const CliResult upload = Run({"upload", "--asf", TestDataPath("bvh/01.asf"), "--amc",
                                TestDataPath("bvh/01_01.amc"), "--json"});
  ASSERT_EQ(upload.exit_code, 0) << upload.err;
  const CliResult text = Run({"upload", "--bvh", TestDataPath("bvh/01_01.bvh")});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("name       01_01.bvh\n"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("frames     121 (1.01 s)\n"), std::string::npos) << text.out;

  const Value clip = ParseJson(Run({"get", "2", "--json"}).out);
  EXPECT_EQ(Member(clip, "format").string_value(), "bvh");
  EXPECT_EQ(Member(clip, "fps").number_value(), 120);
  const Value listing = ParseJson(Run({"list", "--json"}).out);
  ASSERT_EQ(Member(listing, "clips").list_value().values_size(), 2);
  EXPECT_EQ(Member(Member(listing, "clips").list_value().values(0), "format").string_value(),
            "amc");

  const CliResult search =
      Run({"search", "--bvh", TestDataPath("bvh/01_01.bvh"), "-k", "1", "--json"});
  ASSERT_EQ(search.exit_code, 0) << search.err;
  const Value result = ParseJson(search.out);
  ASSERT_GT(Member(result, "hits").list_value().values_size(), 0) << search.out;
  const Value& hit = Member(result, "hits").list_value().values(0);
  EXPECT_EQ(Member(hit, "name").string_value(), "01_01.bvh");  // the stored copy, at distance 0
  EXPECT_EQ(Member(hit, "distance").number_value(), 0);
  // A BVH clip has poses too.
  const std::string bvh_svg = (dir_.path() / "bvh.svg").string();
  const CliResult plotted = Run({"plot", "2", "--out", bvh_svg, "--poses", "3", "--json"});
  ASSERT_EQ(plotted.exit_code, 0) << plotted.err;
  EXPECT_EQ(Member(ParseJson(plotted.out), "poses").number_value(), 3);
  // Segment search takes a BVH example too: the stored copy, from its start, at distance 0.
  const CliResult find = Run({"find", "--bvh", TestDataPath("bvh/01_01.bvh"), "-k", "1", "--json"});
  ASSERT_EQ(find.exit_code, 0) << find.err;
  const Value found = ParseJson(find.out);
  ASSERT_EQ(Member(found, "matches").list_value().values_size(), 1) << find.out;
  const Value& match = Member(found, "matches").list_value().values(0);
  EXPECT_EQ(Member(match, "name").string_value(), "01_01.bvh");
  EXPECT_EQ(Member(match, "start_seconds").number_value(), 0);
  EXPECT_EQ(Member(match, "distance").number_value(), 0);

  // A BVH file holds its skeleton and rate: --asf or --fps with --bvh is a usage error.
  EXPECT_EQ(Run({"upload", "--bvh", TestDataPath("bvh/01_01.bvh"), "--fps", "60"}).exit_code, 2);
  EXPECT_EQ(Run({"search", "--bvh", "x.bvh", "--asf", "y.asf"}).exit_code, 2);
  EXPECT_EQ(Run({"find", "--bvh", "x.bvh", "--fps", "60"}).exit_code, 2);
}

TEST(CliLimitTest, UploadOverTheServersLimitIsResourceExhausted) {
  TempDir dir;
  ServerProcess server(dir.path() / "motionq.db", {"--max-upload-bytes", "10000"});
  ASSERT_FALSE(server.address().empty());
  const CliResult result = RunCli({"upload", "--asf", TestDataPath("07.asf"), "--amc",
                                   TestDataPath("07_01.amc"), "--server", server.address()});
  EXPECT_EQ(result.exit_code, 18) << result.err;  // 10 + RESOURCE_EXHAUSTED
  EXPECT_NE(result.err.find("RESOURCE_EXHAUSTED"), std::string::npos) << result.err;
  const CliResult stats = RunCli({"stats", "--json", "--server", server.address()});
  EXPECT_EQ(Member(ParseJson(stats.out), "clips").number_value(), 0);
}

TEST_F(CliMutationTest, UploadDirReportsAndSkipsABadFileAndExitsOne) {
  // Without labels, 141_01.amc has no skeleton; a garbage AMC is rejected by the server.
  const std::filesystem::path folder = dir_.path() / "clips";
  std::filesystem::create_directory(folder);
  for (const char* name : {"07.asf", "07_01.amc", "141_01.amc", "09.asf", "09_01.amc"}) {
    std::filesystem::copy_file(TestDataPath(name), folder / name);
  }
  std::ofstream(folder / "09_02.amc") << "garbage\n";
  const CliResult text = Run({"upload-dir", folder.string()});
  EXPECT_EQ(text.exit_code, 1) << text.out << text.err;
  EXPECT_NE(text.out.find("FAILED 09_02.amc: INVALID_ARGUMENT"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("FAILED 141_01.amc: NOT_FOUND: no skeleton"), std::string::npos);
  EXPECT_NE(text.out.find("uploaded 2 of 4 clips (2 new, 0 already stored), 464 frames"),
            std::string::npos)
      << text.out;

  const CliResult json_result = Run({"upload-dir", folder.string(), "--json"});
  EXPECT_EQ(json_result.exit_code, 1);
  const Value json = ParseJson(json_result.out);
  EXPECT_EQ(Member(json, "uploaded").list_value().values_size(), 2);
  ASSERT_EQ(Member(json, "failed").list_value().values_size(), 2);
  EXPECT_EQ(Member(Member(json, "failed").list_value().values(0), "file").string_value(),
            "09_02.amc");
  EXPECT_FALSE(Member(Member(json, "uploaded").list_value().values(0), "created").bool_value());

  // A malformed labels file is refused before anything is uploaded.
  std::ofstream(dir_.path() / "bad.tsv") << "07_01.amc\n";
  const CliResult bad_labels =
      Run({"upload-dir", folder.string(), "--labels", (dir_.path() / "bad.tsv").string()});
  EXPECT_EQ(bad_labels.exit_code, 13);
  EXPECT_NE(bad_labels.err.find("bad.tsv:1: expected CLIP<TAB>LABEL"), std::string::npos)
      << bad_labels.err;
}

TEST_F(CliMutationTest, DeleteRemovesTheClipAndASecondDeleteIsNotFound) {
  ASSERT_EQ(Run({"upload", "--asf", TestDataPath("07.asf"), "--amc", TestDataPath("141_01.amc")})
                .exit_code,
            0);
  const CliResult deleted = Run({"delete", "1"});
  EXPECT_EQ(deleted.exit_code, 0) << deleted.err;
  EXPECT_EQ(deleted.out, "deleted clip 1\n");
  EXPECT_EQ(Run({"delete", "1"}).exit_code, 15);
  EXPECT_EQ(Run({"get", "1"}).exit_code, 15);
  const CliResult json = Run({"delete", "1", "--json"});
  EXPECT_EQ(Member(Member(ParseJson(json.out), "error"), "code").string_value(), "NOT_FOUND");
}

TEST_F(CliMutationTest, TrainFitsANewCodebookAndStatsShowsIt) {
  ASSERT_EQ(
      Run({"upload-dir", CopySampleClips(dir_.path() / "clips"), "--asf", TestDataPath("07.asf")})
          .exit_code,
      0);
  const Value before = ParseJson(Run({"stats", "--json"}).out);
  const CliResult train = Run({"train", "--seed", "7", "--json"});
  ASSERT_EQ(train.exit_code, 0) << train.err;
  const Value trained = ParseJson(train.out);
  EXPECT_EQ(Member(trained, "training_clips").number_value(), 5);
  EXPECT_EQ(Member(trained, "requantized_clips").number_value(), 5);
  EXPECT_GT(Member(trained, "codebook_version").number_value(),
            Member(before, "active_codebook_version").number_value());
  const Value after = ParseJson(Run({"stats", "--json"}).out);
  EXPECT_EQ(Member(after, "active_codebook_version").number_value(),
            Member(trained, "codebook_version").number_value());
  EXPECT_EQ(Member(after, "codebooks").number_value(),
            Member(before, "codebooks").number_value() + 1);
  // A filter that matches nothing cannot train.
  const CliResult empty = Run({"train", "--label", "no-such-label"});
  EXPECT_EQ(empty.exit_code, 19) << empty.err;  // 10 + FAILED_PRECONDITION
}

// No server needed.
TEST(CliUsageTest, HelpTextsMatchTheGoldenFiles) {
  for (const std::string command :
       {"upload", "upload-dir", "get", "list", "delete", "search", "find", "plot", "export",
        "export-dir", "train", "stats", "backup", "health"}) {
    const CliResult result = RunCli({command, "--help"});
    EXPECT_EQ(result.exit_code, 0) << command;
    EXPECT_EQ(result.out.rfind("Usage: motionq " + command, 0), 0u) << result.out;
    ExpectMatchesGolden(result.out, "help_" + command + ".txt");
  }
  const CliResult main_help = RunCli({"--help"});
  EXPECT_EQ(main_help.exit_code, 0);
  ExpectMatchesGolden(main_help.out, "help.txt");
}

TEST(CliUsageTest, BadArgumentsPrintUsageAndExitTwo) {
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"no-such-command"},
      {"get"},
      {"get", "abc"},
      {"get", "1", "2"},
      {"list", "--bogus"},
      {"list", "--limit", "-3"},
      {"search"},
      {"search", "--id", "1", "--amc", "x.amc"},
      {"search", "--asf", "x.asf"},
      {"search", "--id", "1", "--metric", "cosine"},
      {"search", "--id", "1", "-k", "0"},
      {"upload", "--amc", "x.amc"},
      {"upload", "--asf", "a", "--amc", "b", "--tag", "novalue"},
      {"upload", "--asf", "a", "--amc", "b", "--fps", "fast"},
      {"upload-dir"},
      {"plot", "1"},
      {"export", "1"},
      {"export", "--out", "x.amc"},
      {"export", "zero", "--out", "x.amc"},
      {"export-dir"},
      {"export-dir", "out", "--tag", "novalue"},
      {"backup"},
      {"health", "--deadline", "0"},
      {"stats", "--server"},
  };
  for (const auto& args : cases) {
    const CliResult result = RunCli(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(result.exit_code, 2) << joined << "\n" << result.err;
    EXPECT_NE(result.err.find("Usage: motionq"), std::string::npos) << joined << result.err;
    EXPECT_TRUE(result.out.empty()) << joined;
  }
}

TEST(CliUsageTest, SecurityFlagsAreCheckedBeforeAnyCall) {
  const CliResult missing_ca = RunCli({"health", "--ca-file", "/nonexistent/ca.pem"});
  EXPECT_EQ(missing_ca.exit_code, 15) << missing_ca.err;  // 10 + NOT_FOUND
  EXPECT_NE(missing_ca.err.find("--ca-file /nonexistent/ca.pem"), std::string::npos)
      << missing_ca.err;
  const CliResult from_env = RunCli({"health"}, {{"MOTIONQ_CA_FILE", "/nonexistent/ca.pem"}});
  EXPECT_EQ(from_env.exit_code, 15) << from_env.err;
  const CliResult half_pair = RunCli({"health", "--cert", "client.pem"});
  EXPECT_EQ(half_pair.exit_code, 2) << half_pair.err;
  EXPECT_NE(half_pair.err.find("--cert and --key"), std::string::npos) << half_pair.err;
}

TEST(CliUsageTest, UnreachableServerFailsClearlyWithinTheDeadline) {
  const std::string address = "127.0.0.1:" + std::to_string(PickFreePort());
  const auto start = std::chrono::steady_clock::now();
  const CliResult result = RunCli({"list", "--server", address, "--deadline", "3"});
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(result.exit_code, 24) << result.err;  // 10 + UNAVAILABLE
  EXPECT_NE(result.err.find("UNAVAILABLE"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("is motionq-server running at " + address), std::string::npos);
  EXPECT_LT(elapsed, std::chrono::milliseconds(3500));
}

TEST(CliUsageTest, ServerThatNeverAnswersHitsTheDeadline) {
  // A socket that accepts TCP connections (the kernel does, from the backlog) but never speaks
  // HTTP/2: the call can only end by its deadline.
  LoopbackListener listener;
  ASSERT_GE(listener.fd(), 0);
  const std::string server = listener.address();

  const auto start = std::chrono::steady_clock::now();
  const CliResult result = RunCli({"health", "--server", server, "--deadline", "1"});
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(result.exit_code, 14) << result.err;  // 10 + DEADLINE_EXCEEDED
  EXPECT_NE(result.err.find("DEADLINE_EXCEEDED"), std::string::npos) << result.err;
  EXPECT_GE(elapsed, std::chrono::milliseconds(900));
  EXPECT_LT(elapsed, std::chrono::milliseconds(2500));
}

}  // namespace
}  // namespace motionq::client::testing
