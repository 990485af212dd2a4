// The demo report: the SVG writer's files are well-formed XML (tinyxml2 parses them) with one
// group per named series holding its points; the analysis of a hand-made recording gives the
// true TCP-to-grasp error and the lift; WriteReport writes every plot and summary.json with the
// fields of docs/json-outputs.md.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <tinyxml2.h>
#include <nlohmann/json.hpp>

#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/support/temp_dir.hpp"
#include "tools/report/demo_report.hpp"
#include "tools/report/svg_plot.hpp"

namespace ambidex::report {
namespace {

/// The series groups of a parsed SVG: data-name -> element.
std::map<std::string, const tinyxml2::XMLElement*> SeriesOf(const tinyxml2::XMLDocument& doc) {
  std::map<std::string, const tinyxml2::XMLElement*> out;
  std::vector<const tinyxml2::XMLElement*> stack = {doc.RootElement()};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    const char* cls = e->Attribute("class");
    if (cls != nullptr && std::string(cls) == "series") out[e->Attribute("data-name")] = e;
    for (auto* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement())
      stack.push_back(c);
  }
  return out;
}

int CountChildren(const tinyxml2::XMLElement* e, const char* name) {
  int n = 0;
  for (auto* c = e->FirstChildElement(name); c != nullptr; c = c->NextSiblingElement(name))
    ++n;
  return n;
}

int PolylinePoints(const tinyxml2::XMLElement* series) {
  const tinyxml2::XMLElement* pl = series->FirstChildElement("polyline");
  if (pl == nullptr || pl->Attribute("points") == nullptr) return 0;
  std::istringstream in(pl->Attribute("points"));
  std::string token;
  int n = 0;
  while (in >> token)
    ++n;
  return n;
}

TEST(SvgPlotTest, FileIsWellFormedXmlWithEverySeries) {
  Figure f;
  f.title = "a <title> & \"quotes\"";
  f.columns = 2;
  Panel a{"lines & points", "x [m]", "y [m]", {}, true, true};
  a.Add({"path <1>", SeriesKind::kLine, {{0, 0}, {1, 2}, {2, 1}, {NAN, 0}, {3, 3}}, "#123456"});
  a.Add({"goals", SeriesKind::kPoints, {{0.5, 0.5}, {1.5, 1.5}}, "#ff0000", false, 2.0});
  Panel b{"arrows and limits", "t [s]", "v", {}, false, true};
  b.Add({"e", SeriesKind::kArrows, {{0, 0}, {1, 1}, {2, 0}, {2, 0}}, "#00ff00"});
  b.Add({"+limit", SeriesKind::kHLine, {{0, 1.0}}, "#d62728", true});
  Panel empty{"empty", "", "", {}, false, false};
  f.panels = {a, b, empty};

  const std::string path = (test_support::TestTempDir() / "svg_plot_test.svg").string();
  WriteSvg(f, path);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  EXPECT_STREQ(doc.RootElement()->Name(), "svg");
  EXPECT_STREQ(doc.RootElement()->Attribute("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_STREQ(doc.RootElement()->FirstChildElement("title")->GetText(), "a <title> & \"quotes\"");
  const auto series = SeriesOf(doc);
  ASSERT_EQ(series.size(), 4u);
  ASSERT_TRUE(series.count("path <1>"));
  EXPECT_EQ(PolylinePoints(series.at("path <1>")), 4) << "the NaN point is skipped";
  EXPECT_STREQ(series.at("path <1>")->Attribute("data-kind"), "line");
  EXPECT_EQ(CountChildren(series.at("goals"), "circle"), 2);
  // Two arrows: a shaft and a two-stroke head for the first; the zero-length one has no head.
  EXPECT_EQ(CountChildren(series.at("e"), "line"), 3 + 1);
  EXPECT_EQ(CountChildren(series.at("+limit"), "line"), 1);
  std::filesystem::remove(path);
}

TEST(SvgPlotTest, NiceTicksAreRoundAndCoverTheRange) {
  const auto t = NiceTicks(0.03, 0.97, 5);
  ASSERT_GE(t.size(), 4u);
  EXPECT_NEAR(t.front(), 0.2, 1e-12);
  EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);
  EXPECT_TRUE(NiceTicks(1.0, 1.0).empty());
  EXPECT_EQ(XmlEscape("a<b>&'\"\x01"), "a&lt;b&gt;&amp;&apos;&quot; ");
}

/// A recording of a fake run on the kitchen scene: a 3-waypoint plan of the left arm, statuses,
/// a true state that ends at the plan's end, and the target rising by `rise`.
class DemoReportTest : public ::testing::Test {
 protected:
  DemoReportTest()
      : scene_(scene::LoadScene(AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml")),
        tree_(model::KinematicTree::FromUrdfFile(scene_.robot.string())),
        eefs_(model::EndEffectorSet::Load(scene_.end_effectors.string(), tree_)) {}

  DemoRecording Make(double rise, double offset_mm) {
    DemoRecording r;
    r.scene_file = "scenes/kitchen.yaml";
    r.seed = 3;
    r.plan_received = r.plan_success = true;
    r.eef = "left";
    r.grasp = "l_side_30";
    r.plan_joints = eefs_.Get("left").chain;
    const std::size_t n = r.plan_joints.size();
    r.plan_waypoints.assign(3 * n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      r.plan_waypoints[n + j] = -0.2;
      r.plan_waypoints[2 * n + j] = -0.4;
    }
    r.planning_ms = 12.5;
    r.approach_id = 2;
    r.lift_id = 4;
    r.exec_names = r.plan_joints;
    for (int i = 0; i <= 50; ++i) {
      ExecSample s;
      s.t = 1.0 + 0.1 * i;
      s.id = 2;
      s.state = i == 50 ? 3 : 1;
      s.progress = i / 50.0;
      s.temporary_goal.assign(n, -0.4 * i / 50.0);
      s.visual_error = {0.004, -0.002, 0.001};
      s.visual_correction_active = true;
      r.exec.push_back(s);
    }
    r.exec.push_back({7.0, 4, 1, 0.0, std::vector<double>(n, -0.4), {0, 0, 0}, false});
    r.exec.push_back({8.0, 4, 3, 1.0, std::vector<double>(n, -0.4), {0, 0, 0}, false});
    r.truth_names = r.plan_joints;
    r.truth_names.push_back("hip_yaw");
    for (int i = 0; i <= 80; ++i) {
      JointSample s;
      s.t = 0.9 + 0.1 * i;
      s.position.assign(n + 1, -0.4 * std::min(1.0, std::max(0.0, (s.t - 1.0) / 5.0)));
      s.position[n] = 0.0;
      s.velocity.assign(n + 1, s.t > 1.0 && s.t < 6.0 ? -0.08 : 0.0);
      r.truth.push_back(s);
    }
    // When the hand closes, the truth is the plan's end; the object sits so that the grasp is
    // offset_mm along x from the true TCP.
    r.close_time = 7.0;
    r.close_truth = r.truth[61];
    Eigen::VectorXd q = tree_.NeutralConfiguration();
    for (std::size_t j = 0; j < n; ++j)
      q[tree_.DofIndex(r.plan_joints[j])] = r.close_truth.position[j];
    std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree_.num_links()));
    tree_.ForwardKinematics(q, poses);
    Eigen::Isometry3d tcp_world =
        scene_.robot_pose * poses[static_cast<std::size_t>(tree_.LinkIndex("tcp_left"))];
    tcp_world.translation().x() += 1e-3 * offset_mm;
    const scene::Grasp& g = scene_.target().GraspsFor("left")->grasps.front();
    EXPECT_EQ(g.name, "l_side_30");
    r.close_target = tcp_world * g.tcp_in_object.inverse();
    for (int i = 0; i <= 80; ++i) {
      Eigen::Isometry3d p = r.close_target;
      if (i > 70) p.translation().z() += rise * (i - 70) / 10.0;
      r.target.push_back({0.9 + 0.1 * i, p});
    }
    r.task_state = "succeeded";
    r.task_message = "lifted";
    r.wall_s = 4.2;
    return r;
  }

  scene::Scene scene_;
  model::KinematicTree tree_;
  model::EndEffectorSet eefs_;
};

TEST_F(DemoReportTest, AnalysisMeasuresTheTrueErrorAndTheLift) {
  const DemoRecording r = Make(0.05, 3.0);
  const DemoAnalysis a = Analyze(r, scene_, tree_, eefs_);
  EXPECT_NEAR(a.final_tcp_error_mm, 3.0, 1e-6);
  EXPECT_NEAR(a.min_tcp_to_grasp_mm, 3.0, 1e-6) << "the TCP rests at the plan's end from t = 6";
  EXPECT_NEAR(a.object_rise_m, 0.05, 1e-9);
  EXPECT_TRUE(a.object_lifted);
  EXPECT_TRUE(a.success);
  EXPECT_NEAR(a.approach_s, 5.0, 1e-9);
  EXPECT_NEAR(a.lift_s, 1.0, 1e-9);
  EXPECT_NEAR(a.max_velocity_ratio, 0.08, 1e-9);  // limits are 1 rad/s
  EXPECT_NEAR(a.max_visual_error_mm, 1e3 * std::sqrt(16e-6 + 4e-6 + 1e-6), 1e-9);

  const DemoAnalysis low = Analyze(Make(0.01, 0.0), scene_, tree_, eefs_);
  EXPECT_FALSE(low.object_lifted) << "1 cm is below the lifted threshold";
  EXPECT_FALSE(low.success);
  EXPECT_NEAR(low.final_tcp_error_mm, 0.0, 1e-6);

  DemoRecording never = Make(0.0, 0.0);
  never.close_time = -1.0;
  never.task_state = "failed";
  EXPECT_TRUE(std::isnan(Analyze(never, scene_, tree_, eefs_).final_tcp_error_mm));
  EXPECT_TRUE(
      SummaryJson(never, Analyze(never, scene_, tree_, eefs_))["final_tcp_error_mm"].is_null());
}

// The error is measured where the target is when the hand closes; a push by the open hand
// (the target stood 4 mm along y elsewhere when the approach started) is reported apart.
TEST_F(DemoReportTest, AnalysisSeparatesAPushOfTheTargetFromTheTcpError) {
  DemoRecording r = Make(0.05, 3.0);
  for (ObjectSample& s : r.target)
    if (s.t < 3.0) s.pose.translation().y() += 0.004;
  const DemoAnalysis a = Analyze(r, scene_, tree_, eefs_);
  EXPECT_NEAR(a.final_tcp_error_mm, 3.0, 1e-6);
  EXPECT_NEAR(a.object_shift_mm, 4.0, 1e-6);
  EXPECT_NEAR(a.final_tcp_error_start_object_mm, 5.0, 1e-6);  // (-3, -4, 0) mm
  const scene::Grasp& g = scene_.target().GraspsFor("left")->grasps.front();
  const Eigen::Vector3d in_grasp = (r.close_target * g.tcp_in_object).linear().transpose() *
                                   Eigen::Vector3d(-3.0, 0.0, 0.0);  // TCP minus grasp
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(a.final_tcp_error_in_grasp_mm[static_cast<std::size_t>(i)], in_grasp[i], 1e-6);
  const nlohmann::json j = SummaryJson(r, a);
  EXPECT_NEAR(j["object_shift_mm"].get<double>(), 4.0, 1e-6);
  EXPECT_EQ(j["final_tcp_error_in_grasp_mm"].size(), 3u);

  DemoRecording never = Make(0.0, 0.0);
  never.close_time = -1.0;
  EXPECT_TRUE(
      SummaryJson(never, Analyze(never, scene_, tree_, eefs_))["object_shift_mm"].is_null());
}

TEST_F(DemoReportTest, ARecoveredRunMeasuresTheShiftFromTheFirstApproachAndListsTheAttempts) {
  DemoRecording r = Make(0.05, 0.0);
  // A first approach (id 1) that started at 0.95 s while the target stood 6 mm off, stopped,
  // backed off; the approach of id 2 closed the hand.
  r.exec.insert(r.exec.begin(), {0.95, 1, 1, 0.0, {}, {0, 0, 0}, false});
  for (ObjectSample& s : r.target)
    if (s.t < 0.97) s.pose.translation().y() += 0.006;
  EXPECT_NEAR(Analyze(r, scene_, tree_, eefs_).object_shift_mm, 0.0, 1e-6)
      << "without first_approach_id the shift is the last approach's";
  r.first_approach_id = 1;
  const DemoAnalysis a = Analyze(r, scene_, tree_, eefs_);
  EXPECT_NEAR(a.object_shift_mm, 6.0, 1e-6);
  EXPECT_NEAR(a.final_tcp_error_mm, 0.0, 1e-6) << "the error is the closing approach's";
  r.recoveries = {
      "recovery 1 of 2: collision_stop of eef right grasp r_side_45 at 53 % (collision force "
      "(filtered |F| 86.6 N)): re-planned: eef left grasp l_side_30: executing 3 waypoints"};
  const nlohmann::json j = SummaryJson(r, a);
  ASSERT_EQ(j["recoveries"].size(), 1u);
  EXPECT_EQ(j["recoveries"][0]["attempt"], 1);
  EXPECT_EQ(j["recoveries"][0]["cause"], "collision_stop");
  EXPECT_EQ(j["recoveries"][0]["status"], r.recoveries[0]);
  EXPECT_TRUE(SummaryJson(Make(0.05, 0.0), a)["recoveries"].empty());
}

TEST_F(DemoReportTest, ReportFolderHoldsWellFormedPlotsWithTheSeriesAndTheSummary) {
  const DemoRecording r = Make(0.05, 2.0);
  const DemoAnalysis a = Analyze(r, scene_, tree_, eefs_);
  const std::string dir = (test_support::TestTempDir() / "report" / "nested").string();
  std::filesystem::remove_all(dir);
  const auto files = WriteReport(dir, r, a, scene_, tree_, eefs_);
  ASSERT_EQ(files.size(), 4u);

  tinyxml2::XMLDocument ws;
  ASSERT_EQ(ws.LoadFile((dir + "/workspace.svg").c_str()), tinyxml2::XML_SUCCESS) << ws.ErrorStr();
  const auto s = SeriesOf(ws);
  ASSERT_TRUE(s.count("planned TCP path"));
  ASSERT_TRUE(s.count("temporary goals"));
  ASSERT_TRUE(s.count("executed TCP path (true)"));
  ASSERT_TRUE(s.count("grasp (true)"));
  const auto vc = std::find_if(s.begin(), s.end(), [](const auto& kv) {
    return kv.first.rfind("visual correction e (x", 0) == 0;
  });
  ASSERT_NE(vc, s.end());
  EXPECT_GT(CountChildren(vc->second, "line"), 10) << "displacement arrows";
  EXPECT_EQ(PolylinePoints(s.at("planned TCP path")), 2 * 10 + 1);
  EXPECT_EQ(CountChildren(s.at("temporary goals"), "circle"), 51);
  EXPECT_GT(PolylinePoints(s.at("executed TCP path (true)")), 50);

  tinyxml2::XMLDocument jv;
  ASSERT_EQ(jv.LoadFile((dir + "/joint_velocities.svg").c_str()), tinyxml2::XML_SUCCESS);
  int panels = 0, velocity = 0, limits = 0;
  for (auto* g = jv.RootElement()->FirstChildElement("g"); g; g = g->NextSiblingElement("g")) {
    ++panels;
    for (auto* c = g->FirstChildElement("g"); c; c = c->NextSiblingElement("g")) {
      const char* name = c->Attribute("data-name");
      if (name == nullptr) continue;
      velocity += std::string(name) == "velocity";
      limits += std::string(name) == "+limit" || std::string(name) == "-limit";
    }
  }
  EXPECT_EQ(panels, 7) << "one panel per arm joint";
  EXPECT_EQ(velocity, 7);
  EXPECT_EQ(limits, 14);

  tinyxml2::XMLDocument er;
  ASSERT_EQ(er.LoadFile((dir + "/errors.svg").c_str()), tinyxml2::XML_SUCCESS);
  const auto es = SeriesOf(er);
  EXPECT_TRUE(es.count("visual error |e|"));
  EXPECT_GT(PolylinePoints(es.at("true TCP to grasp distance")), 10);

  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"success", "eef", "grasp", "planning_ms", "execution_s",
                          "final_tcp_error_mm", "object_lifted", "seed"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["eef"], "left");
  EXPECT_EQ(j["grasp"], "l_side_30");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_NEAR(j["final_tcp_error_mm"].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(j["execution_s"].get<double>(), 5.0, 1e-9);
  std::filesystem::remove_all(test_support::TestTempDir() / "report");
}

}  // namespace
}  // namespace ambidex::report
