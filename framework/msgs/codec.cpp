#include "framework/msgs/codec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "framework/msgs/messages.hpp"

namespace ambidex::msgs {
namespace {

using nlohmann::json;

// ---- YAML -> JSON (scalars typed by their spelling) ----
json FromYamlNode(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Sequence: {
      json out = json::array();
      for (const auto& child : node)
        out.push_back(FromYamlNode(child));
      return out;
    }
    case YAML::NodeType::Map: {
      json out = json::object();
      for (const auto& kv : node) {
        if (!kv.first.IsScalar())
          throw InputError(
              fmt::format("line {}: a key must be a string", kv.first.Mark().line + 1));
        out[kv.first.Scalar()] = FromYamlNode(kv.second);
      }
      return out;
    }
    case YAML::NodeType::Scalar: {
      const std::string text = node.Scalar();
      if (node.Tag() == "!") return text;  // quoted
      std::int64_t i;
      std::uint64_t u;
      double d;
      bool b;
      if (YAML::convert<std::int64_t>::decode(node, i)) return i;
      if (YAML::convert<std::uint64_t>::decode(node, u)) return u;
      if (YAML::convert<double>::decode(node, d)) return d;
      if (YAML::convert<bool>::decode(node, b)) return b;
      return text;
    }
    default:
      return nullptr;
  }
}

// ---- field helpers ----
void Expect(bool ok, const std::string& field, const char* what) {
  if (!ok) throw InputError("field '" + field + "': expected " + what);
}
void CheckKeys(const json& j, const std::string& where, std::initializer_list<const char*> keys) {
  Expect(j.is_object(), where.empty() ? "(message)" : where, "a map");
  for (const auto& [k, v] : j.items()) {
    bool known = false;
    for (const char* key : keys)
      known = known || k == key;
    if (!known) throw InputError("unknown field '" + (where.empty() ? k : where + "." + k) + "'");
  }
}
std::string Sub(const std::string& where, const char* key) {
  return where.empty() ? key : where + "." + key;
}
// A value as the message names it: NaN as nan (JSON would write null).
std::string Spelling(const json& v) {
  // The text may hold any bytes (`topic pub` input): invalid UTF-8 is shown as U+FFFD.
  return v.is_number_float() ? fmt::format("{}", v.get<double>())
                             : v.dump(-1, ' ', false, json::error_handler_t::replace);
}
double Num(const json& v, const std::string& f) {
  Expect(v.is_number(), f, "a number");
  const double d = v.get<double>();
  if (!std::isfinite(d))
    throw InputError("field '" + f + "': expected a finite number, got " + Spelling(v));
  return d;
}
// An integer field of type T: an integer within T's range (no wrap of -1 into an unsigned).
template <class T>
T Int(const json& v, const std::string& f) {
  const bool fits = v.is_number_unsigned()
                        ? std::in_range<T>(v.get<std::uint64_t>())
                        : v.is_number_integer() && std::in_range<T>(v.get<std::int64_t>());
  if (!fits) {
    throw InputError(fmt::format("field '{}': expected an integer in [{}, {}], got {}", f,
                                 std::numeric_limits<T>::min(), std::numeric_limits<T>::max(),
                                 Spelling(v)));
  }
  return v.is_number_unsigned() ? static_cast<T>(v.get<std::uint64_t>())
                                : static_cast<T>(v.get<std::int64_t>());
}
std::string Item(const std::string& field, std::size_t i) {
  return field + "[" + std::to_string(i) + "]";
}
template <class F>
void If(const json& j, const char* key, F&& f) {
  if (auto it = j.find(key); it != j.end()) f(*it);
}
void Str(const json& j, const char* key, const std::string& where, char*& out) {
  If(j, key, [&](const json& v) {
    Expect(v.is_string(), Sub(where, key), "a string");
    SetString(out, v.get<std::string>());
  });
}
void Doubles(const json& j, const char* key, const std::string& where, dds_sequence_double& out) {
  If(j, key, [&](const json& v) {
    Expect(v.is_array(), Sub(where, key), "a list of numbers");
    std::vector<double> values;
    for (std::size_t i = 0; i < v.size(); ++i)
      values.push_back(Num(v[i], Item(Sub(where, key), i)));
    Assign(out, values);
  });
}
void Strings(const json& j, const char* key, const std::string& where, dds_sequence_string& out) {
  If(j, key, [&](const json& v) {
    Expect(v.is_array(), Sub(where, key), "a list of strings");
    std::vector<std::string> values;
    for (const auto& e : v) {
      Expect(e.is_string(), Sub(where, key), "a list of strings");
      values.push_back(e.get<std::string>());
    }
    Assign(out, values);
  });
}
template <std::size_t N>
void Array(const json& j, const char* key, const std::string& where, double (&out)[N]) {
  If(j, key, [&](const json& v) {
    Expect(v.is_array() && v.size() == N, Sub(where, key), N == 3 ? "3 numbers" : "4 numbers");
    for (std::size_t i = 0; i < N; ++i)
      out[i] = Num(v[i], Item(Sub(where, key), i));
  });
}

json ToJson(const char* s) {
  return std::string(View(s));
}
json ToJson(const dds_sequence_double& s) {
  auto v = View(s);
  return json(std::vector<double>(v.begin(), v.end()));
}
json ToJson(const dds_sequence_string& s) {
  return json(ToStrings(s));
}
json ToJson(const ambidex_msgs_Time& t) {
  return {{"sec", t.sec}, {"nanosec", t.nanosec}};
}
json ToJson(const ambidex_msgs_Header& h) {
  return {{"stamp", ToJson(h.stamp)}, {"frame_id", ToJson(h.frame_id)}};
}
json ToJson(const ambidex_msgs_Pose& p) {
  return {
      {"position", {p.position[0], p.position[1], p.position[2]}},
      {"orientation", {p.orientation[0], p.orientation[1], p.orientation[2], p.orientation[3]}}};
}

void FromJson(const json& j, const std::string& w, ambidex_msgs_Time& t) {
  CheckKeys(j, w, {"sec", "nanosec"});
  If(j, "sec", [&](const json& v) { t.sec = Int<std::int64_t>(v, Sub(w, "sec")); });
  If(j, "nanosec", [&](const json& v) {
    const auto ns = Int<std::uint32_t>(v, Sub(w, "nanosec"));
    Expect(ns < 1'000'000'000, Sub(w, "nanosec"), "an integer in [0, 1e9)");
    t.nanosec = ns;
  });
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_Header& h) {
  CheckKeys(j, w, {"stamp", "frame_id"});
  If(j, "stamp", [&](const json& v) { FromJson(v, Sub(w, "stamp"), h.stamp); });
  Str(j, "frame_id", w, h.frame_id);
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_Pose& p) {
  CheckKeys(j, w, {"position", "orientation"});
  p.orientation[3] = 1.0;
  Array(j, "position", w, p.position);
  Array(j, "orientation", w, p.orientation);
  const double norm =
      std::sqrt(p.orientation[0] * p.orientation[0] + p.orientation[1] * p.orientation[1] +
                p.orientation[2] * p.orientation[2] + p.orientation[3] * p.orientation[3]);
  if (std::abs(norm - 1.0) > 1e-6) {
    throw InputError(
        fmt::format("field '{}': expected a unit quaternion [x, y, z, w], got one of norm {}",
                    Sub(w, "orientation"), norm));
  }
}
template <class T>
void HeaderOf(const json& j, const std::string& w, T& m) {
  If(j, "header", [&](const json& v) { FromJson(v, Sub(w, "header"), m.header); });
}

// ---- per message ----
json ToJson(const ambidex_msgs_Counter& m) {
  return {{"seq", m.seq}, {"stamp", ToJson(m.stamp)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_Counter& m) {
  CheckKeys(j, w, {"seq", "stamp"});
  If(j, "seq", [&](const json& v) { m.seq = Int<std::uint64_t>(v, Sub(w, "seq")); });
  If(j, "stamp", [&](const json& v) { FromJson(v, "stamp", m.stamp); });
}
json ToJson(const ambidex_msgs_Float64& m) {
  return {{"header", ToJson(m.header)}, {"data", m.data}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_Float64& m) {
  CheckKeys(j, w, {"header", "data"});
  HeaderOf(j, w, m);
  If(j, "data", [&](const json& v) { m.data = Num(v, Sub(w, "data")); });
}
json ToJson(const ambidex_msgs_Float64Array& m) {
  return {{"header", ToJson(m.header)}, {"data", ToJson(m.data)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_Float64Array& m) {
  CheckKeys(j, w, {"header", "data"});
  HeaderOf(j, w, m);
  Doubles(j, "data", w, m.data);
}
json ToJson(const ambidex_msgs_Text& m) {
  return {{"header", ToJson(m.header)}, {"data", ToJson(m.data)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_Text& m) {
  CheckKeys(j, w, {"header", "data"});
  HeaderOf(j, w, m);
  Str(j, "data", w, m.data);
}
json ToJson(const ambidex_msgs_PoseStamped& m) {
  return {{"header", ToJson(m.header)}, {"pose", ToJson(m.pose)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_PoseStamped& m) {
  CheckKeys(j, w, {"header", "pose"});
  HeaderOf(j, w, m);
  m.pose.orientation[3] = 1.0;
  If(j, "pose", [&](const json& v) { FromJson(v, Sub(w, "pose"), m.pose); });
}
json ToJson(const ambidex_msgs_Clock& m) {
  return {{"sim_time", ToJson(m.sim_time)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_Clock& m) {
  CheckKeys(j, w, {"sim_time"});
  If(j, "sim_time", [&](const json& v) { FromJson(v, "sim_time", m.sim_time); });
}
json ToJson(const ambidex_msgs_ComponentStatus& m) {
  return {{"header", ToJson(m.header)},
          {"name", ToJson(m.name)},
          {"type_name", ToJson(m.type_name)},
          {"state", ToJson(m.state)},
          {"message", ToJson(m.message)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_ComponentStatus& m) {
  CheckKeys(j, w, {"header", "name", "type_name", "state", "message"});
  HeaderOf(j, w, m);
  Str(j, "name", w, m.name);
  Str(j, "type_name", w, m.type_name);
  Str(j, "state", w, m.state);
  Str(j, "message", w, m.message);
}
json ToJson(const ambidex_msgs_JointState& m) {
  return {{"header", ToJson(m.header)},
          {"names", ToJson(m.names)},
          {"position", ToJson(m.position)},
          {"velocity", ToJson(m.velocity)},
          {"effort", ToJson(m.effort)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_JointState& m) {
  CheckKeys(j, w, {"header", "names", "position", "velocity", "effort"});
  HeaderOf(j, w, m);
  Strings(j, "names", w, m.names);
  Doubles(j, "position", w, m.position);
  Doubles(j, "velocity", w, m.velocity);
  Doubles(j, "effort", w, m.effort);
}
json ToJson(const ambidex_msgs_JointVelocityCommand& m) {
  return {
      {"header", ToJson(m.header)}, {"names", ToJson(m.names)}, {"velocity", ToJson(m.velocity)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_JointVelocityCommand& m) {
  CheckKeys(j, w, {"header", "names", "velocity"});
  HeaderOf(j, w, m);
  Strings(j, "names", w, m.names);
  Doubles(j, "velocity", w, m.velocity);
}
json ToJson(const ambidex_msgs_JointTrajectory& m) {
  return {{"header", ToJson(m.header)},
          {"names", ToJson(m.names)},
          {"waypoint_count", m.waypoint_count},
          {"waypoints", ToJson(m.waypoints)},
          {"time_from_start", ToJson(m.time_from_start)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_JointTrajectory& m) {
  CheckKeys(j, w, {"header", "names", "waypoint_count", "waypoints", "time_from_start"});
  HeaderOf(j, w, m);
  Strings(j, "names", w, m.names);
  If(j, "waypoint_count",
     [&](const json& v) { m.waypoint_count = Int<std::uint32_t>(v, Sub(w, "waypoint_count")); });
  Doubles(j, "waypoints", w, m.waypoints);
  Doubles(j, "time_from_start", w, m.time_from_start);
}
json ToJson(const ambidex_msgs_Wrench& m) {
  return {{"header", ToJson(m.header)},
          {"force", {m.force[0], m.force[1], m.force[2]}},
          {"torque", {m.torque[0], m.torque[1], m.torque[2]}}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_Wrench& m) {
  CheckKeys(j, w, {"header", "force", "torque"});
  HeaderOf(j, w, m);
  Array(j, "force", w, m.force);
  Array(j, "torque", w, m.torque);
}
json ToJson(const ambidex_msgs_HandMarkerObservation& m) {
  return {{"header", ToJson(m.header)},
          {"eef", ToJson(m.eef)},
          {"position", {m.position[0], m.position[1], m.position[2]}},
          {"visible", m.visible}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_HandMarkerObservation& m) {
  CheckKeys(j, w, {"header", "eef", "position", "visible"});
  HeaderOf(j, w, m);
  Str(j, "eef", w, m.eef);
  Array(j, "position", w, m.position);
  If(j, "visible", [&](const json& v) {
    Expect(v.is_boolean(), Sub(w, "visible"), "true or false");
    m.visible = v.get<bool>();
  });
}
const char* kShapes[] = {"SHAPE_BOX", "SHAPE_CYLINDER", "SHAPE_SPHERE", "SHAPE_CAPSULE"};
json ToJson(const ambidex_msgs_ObjectPose& o) {
  return {{"name", ToJson(o.name)},
          {"pose", ToJson(o.pose)},
          {"shape",
           {{"kind", o.shape.kind <= 3 ? kShapes[o.shape.kind] : "?"},
            {"dimensions", ToJson(o.shape.dimensions)}}}};
}
json ToJson(const ambidex_msgs_ObjectList& m) {
  json objects = json::array();
  for (const auto& o : View(m.objects))
    objects.push_back(ToJson(o));
  return {{"header", ToJson(m.header)}, {"objects", objects}};
}
json ToJson(const ambidex_msgs_Scene& m) {
  json obstacles = json::array();
  for (const auto& o : View(m.obstacles))
    obstacles.push_back(ToJson(o));
  json grasps = json::object();
  for (const auto& g : View(m.grasps)) {
    json list = json::array();
    for (const auto& grasp : View(g.grasps))
      list.push_back({{"name", ToJson(grasp.name)}, {"pose", ToJson(grasp.pose)}});
    grasps[std::string(View(g.eef))] = list;
  }
  return {{"header", ToJson(m.header)},
          {"obstacles", obstacles},
          {"target", ToJson(m.target)},
          {"grasps", grasps}};
}
const char* kModes[] = {"PLAN_GRASP", "PLAN_JOINTS"};
json ToJson(const ambidex_msgs_PlanRequest& m) {
  return {{"header", ToJson(m.header)},
          {"id", m.id},
          {"mode", m.mode <= 1 ? kModes[m.mode] : "?"},
          {"eef", ToJson(m.eef)},
          {"grasp", ToJson(m.grasp)},
          {"goal_names", ToJson(m.goal_names)},
          {"goal_positions", ToJson(m.goal_positions)},
          {"timeout_s", m.timeout_s},
          {"seed", m.seed},
          {"start_names", ToJson(m.start_names)},
          {"start_positions", ToJson(m.start_positions)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_PlanRequest& m) {
  CheckKeys(j, w,
            {"header", "id", "mode", "eef", "grasp", "goal_names", "goal_positions", "timeout_s",
             "seed", "start_names", "start_positions"});
  HeaderOf(j, w, m);
  If(j, "id", [&](const json& v) { m.id = Int<std::uint64_t>(v, Sub(w, "id")); });
  If(j, "mode", [&](const json& v) {
    Expect(v.is_string() && (v == "PLAN_GRASP" || v == "PLAN_JOINTS"), "mode",
           "PLAN_GRASP or PLAN_JOINTS");
    m.mode = v == "PLAN_GRASP" ? ambidex_msgs_PLAN_GRASP : ambidex_msgs_PLAN_JOINTS;
  });
  Str(j, "eef", w, m.eef);
  Str(j, "grasp", w, m.grasp);
  Strings(j, "goal_names", w, m.goal_names);
  Doubles(j, "goal_positions", w, m.goal_positions);
  If(j, "timeout_s", [&](const json& v) { m.timeout_s = Num(v, Sub(w, "timeout_s")); });
  If(j, "seed", [&](const json& v) { m.seed = Int<std::uint64_t>(v, Sub(w, "seed")); });
  Strings(j, "start_names", w, m.start_names);
  Doubles(j, "start_positions", w, m.start_positions);
}
json ToJson(const ambidex_msgs_PlanResult& m) {
  return {{"header", ToJson(m.header)},
          {"id", m.id},
          {"success", m.success},
          {"reason", ToJson(m.reason)},
          {"eef", ToJson(m.eef)},
          {"grasp", ToJson(m.grasp)},
          {"path", ToJson(m.path)},
          {"timings",
           {{"planning_ms", m.timings.planning_ms},
            {"smoothing_ms", m.timings.smoothing_ms},
            {"total_ms", m.timings.total_ms}}}};
}
json ToJson(const ambidex_msgs_PlanCancel& m) {
  return {{"id", m.id}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_PlanCancel& m) {
  CheckKeys(j, w, {"id"});
  If(j, "id", [&](const json& v) { m.id = Int<std::uint64_t>(v, Sub(w, "id")); });
}

// ---- execution.idl ----
template <class Enum, std::size_t N>
json EnumName(Enum value, const char* const (&names)[N]) {
  const auto i = static_cast<std::size_t>(value);
  return i < N ? names[i] : "?";
}
template <std::size_t N>
json Vec3(const double (&v)[N]) {
  return json(std::vector<double>(v, v + N));
}
json ToJson(const ambidex_msgs_ExecuteRequest& m) {
  return {{"header", ToJson(m.header)}, {"id", m.id},
          {"eef", ToJson(m.eef)},       {"grasp", ToJson(m.grasp)},
          {"path", ToJson(m.path)},     {"visual_correction", m.visual_correction},
          {"compliance", m.compliance}};
}
json ToJson(const ambidex_msgs_ExecuteCancel& m) {
  return {{"id", m.id}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_ExecuteCancel& m) {
  CheckKeys(j, w, {"id"});
  If(j, "id", [&](const json& v) { m.id = Int<std::uint64_t>(v, Sub(w, "id")); });
}
const char* const kExecutionStates[] = {"EXEC_IDLE",      "EXEC_RUNNING", "EXEC_PAUSED",
                                        "EXEC_SUCCEEDED", "EXEC_FAILED",  "EXEC_STOPPED"};
json ToJson(const ambidex_msgs_ExecutionStatus& m) {
  return {{"header", ToJson(m.header)},
          {"id", m.id},
          {"state", EnumName(m.state, kExecutionStates)},
          {"reason", ToJson(m.reason)},
          {"progress", m.progress},
          {"segment", m.segment},
          {"names", ToJson(m.names)},
          {"temporary_goal", ToJson(m.temporary_goal)},
          {"cspace_delta", ToJson(m.cspace_delta)},
          {"command", ToJson(m.command)},
          {"visual_error", Vec3(m.visual_error)},
          {"visual_correction_active", m.visual_correction_active}};
}
const char* const kComplianceModes[] = {"COMPLIANCE_IDLE", "COMPLIANCE_YIELD", "COMPLIANCE_STOP"};
json ToJson(const ambidex_msgs_ComplianceCommand& m) {
  return {{"header", ToJson(m.header)},
          {"eef", ToJson(m.eef)},
          {"mode", EnumName(m.mode, kComplianceModes)},
          {"names", ToJson(m.names)},
          {"velocity_offset", ToJson(m.velocity_offset)},
          {"force", Vec3(m.force)},
          {"torque", Vec3(m.torque)}};
}
const char* const kHandActions[] = {"HAND_OPEN", "HAND_CLOSE"};
json ToJson(const ambidex_msgs_HandCommand& m) {
  return {{"header", ToJson(m.header)},
          {"id", m.id},
          {"eef", ToJson(m.eef)},
          {"action", EnumName(m.action, kHandActions)}};
}
void FromJson(const json& j, const std::string& w, ambidex_msgs_HandCommand& m) {
  CheckKeys(j, w, {"header", "id", "eef", "action"});
  HeaderOf(j, w, m);
  If(j, "id", [&](const json& v) { m.id = Int<std::uint64_t>(v, Sub(w, "id")); });
  Str(j, "eef", w, m.eef);
  If(j, "action", [&](const json& v) {
    Expect(v.is_string() && (v == "HAND_OPEN" || v == "HAND_CLOSE"), Sub(w, "action"),
           "HAND_OPEN or HAND_CLOSE");
    m.action = v == "HAND_OPEN" ? ambidex_msgs_HAND_OPEN : ambidex_msgs_HAND_CLOSE;
  });
}
json ToJson(const ambidex_msgs_HandState& m) {
  return {{"header", ToJson(m.header)},
          {"eef", ToJson(m.eef)},
          {"closed", m.closed},
          {"grasped_object", ToJson(m.grasped_object)},
          {"last_command_id", m.last_command_id}};
}

template <class T>
std::string Dump(const void* sample) {
  // A string field may hold any bytes (a recording from elsewhere): invalid UTF-8 becomes U+FFFD
  // instead of an exception.
  return ToJson(*static_cast<const T*>(sample))
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

template <class T>
void Parse(const std::string& text, void* sample) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(std::string("message text does not parse: ") + e.what());
  }
  json j = node.IsNull() ? json::object() : FromYamlNode(node);
  if constexpr (requires(T & m) { FromJson(j, std::string(), m); }) {
    FromJson(j, "", *static_cast<T*>(sample));
  } else {
    throw InputError(std::string(transport::MessageTraits<T>::kTypeName) +
                     " cannot be written from text yet");
  }
}

template <class T>
MessageCodec Make() {
  return {transport::MessageTraits<T>::kTypeName, transport::MessageTraits<T>::Descriptor(),
          &Dump<T>, &Parse<T>};
}

}  // namespace

const std::vector<MessageCodec>& AllCodecs() {
  static const std::vector<MessageCodec> codecs = {
      Make<ambidex_msgs_Counter>(),
      Make<ambidex_msgs_Float64>(),
      Make<ambidex_msgs_Float64Array>(),
      Make<ambidex_msgs_Text>(),
      Make<ambidex_msgs_PoseStamped>(),
      Make<ambidex_msgs_Clock>(),
      Make<ambidex_msgs_ComponentStatus>(),
      Make<ambidex_msgs_JointState>(),
      Make<ambidex_msgs_JointVelocityCommand>(),
      Make<ambidex_msgs_JointTrajectory>(),
      Make<ambidex_msgs_Wrench>(),
      Make<ambidex_msgs_HandMarkerObservation>(),
      Make<ambidex_msgs_ObjectList>(),
      Make<ambidex_msgs_Scene>(),
      Make<ambidex_msgs_PlanRequest>(),
      Make<ambidex_msgs_PlanResult>(),
      Make<ambidex_msgs_PlanCancel>(),
      Make<ambidex_msgs_ExecuteRequest>(),
      Make<ambidex_msgs_ExecuteCancel>(),
      Make<ambidex_msgs_ExecutionStatus>(),
      Make<ambidex_msgs_ComplianceCommand>(),
      Make<ambidex_msgs_HandCommand>(),
      Make<ambidex_msgs_HandState>(),
  };
  return codecs;
}

const MessageCodec* FindCodec(std::string_view type_name) {
  for (const auto& c : AllCodecs())
    if (type_name == c.type_name) return &c;
  return nullptr;
}

void* AllocSample(const MessageCodec& codec) {
  return dds_alloc(codec.descriptor->m_size);  // zeroed
}

void FreeSample(const MessageCodec& codec, void* sample) {
  dds_sample_free(sample, codec.descriptor, DDS_FREE_ALL);
}

}  // namespace ambidex::msgs
