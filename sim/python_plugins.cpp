#include "sim/python_plugins.hpp"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cstdlib>
#include <deque>
#include <mutex>

#include "base/errors.hpp"
#include "estimators/world_model.hpp"
#include "sim/plugins.hpp"

namespace py = pybind11;

namespace wmsim {

namespace {

// The interpreter: the one this code runs in (the wmsim Python module), or one started at the
// first Python plugin and kept for the process's life (the wmsim program).
void ensure_interpreter() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (Py_IsInitialized()) return;
    py::initialize_interpreter();
    std::atexit([] { py::finalize_interpreter(); });
  });
}

// "ValueError: bad (at model.py:12 in report; model.py:30 in helper)": the exception and where it
// was raised, innermost last, on one line.
std::string describe(const py::error_already_set& e) {
  std::string what =
      py::str(e.type().attr("__name__")).cast<std::string>() + ": " + py::str(e.value()).cast<std::string>();
  try {
    py::object tb = e.trace();
    std::string where;
    if (!tb.is_none()) {
      py::list frames = py::module_::import("traceback").attr("extract_tb")(tb);
      for (py::handle f : frames) {
        where += (where.empty() ? "" : "; ") + py::str(f.attr("filename")).cast<std::string>() + ":" +
                 std::to_string(f.attr("lineno").cast<int>()) + " in " + py::str(f.attr("name")).cast<std::string>();
      }
    }
    if (!where.empty()) what += " (traceback: " + where + ")";
  } catch (const std::exception&) {
  }
  return what;
}

py::array_t<double> vec(std::initializer_list<double> v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  double* p = a.mutable_data();
  for (double x : v) *p++ = x;
  return a;
}

py::array_t<double> points(const std::vector<Vec2>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i) {
    m(static_cast<py::ssize_t>(i), 0) = v[i].x;
    m(static_cast<py::ssize_t>(i), 1) = v[i].y;
  }
  return a;
}

// What a Python value is, for messages: "None", "a list of 3", "a float64 array of shape (2, 2)".
std::string given(py::handle h) {
  if (h.is_none()) return "None";
  if (py::isinstance<py::array>(h)) {
    const py::array a = py::reinterpret_borrow<py::array>(h);
    std::string shape;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    if (a.ndim() == 1) shape += ",";
    return "a " + py::str(a.dtype()).cast<std::string>() + " array of shape (" + shape + ")";
  }
  const std::string type = py::str(h.get_type().attr("__name__")).cast<std::string>();
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h) || py::isinstance<py::dict>(h)) {
    return "a " + type + " of " + std::to_string(py::len(h));
  }
  std::string repr = py::repr(h).cast<std::string>();
  if (repr.size() > 40) repr = repr.substr(0, 37) + "...";
  return "a " + type + " (" + repr + ")";
}

[[noreturn]] void bad(const std::string& message) { throw PluginAnswerError(message); }

// Where a value is in a plugin's answer ("its answer: teammates: 2: velocity"): a chain on the
// stack, written out only for a message, so a well-formed answer costs no string.
struct AnswerPath {
  const AnswerPath* parent = nullptr;
  const char* key = nullptr;  ///< or, when null, the entry `index`
  long long index = -1;
  std::string str() const {
    return (parent ? parent->str() + ": " : std::string()) + (key ? std::string(key) : std::to_string(index));
  }
};

// n finite numbers (a list, tuple or array of any shape with n elements, e.g. 2 x 2 for n = 4).
std::vector<double> numbers(py::handle h, std::size_t n, const AnswerPath& what, const char* expected) {
  if (h.is_none() || py::isinstance<py::str>(h) || py::isinstance<py::dict>(h)) {
    bad(what.str() + ": got " + given(h) + "; expected " + expected);
  }
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  } catch (const std::exception&) {
  }
  if (!a || static_cast<std::size_t>(a.size()) != n) {
    PyErr_Clear();
    bad(what.str() + ": got " + given(h) + "; expected " + expected);
  }
  return {a.data(), a.data() + n};
}

double number(py::handle h, const AnswerPath& what) {
  if (!py::isinstance<py::float_>(h) && !py::isinstance<py::int_>(h) &&
      !(py::isinstance<py::array>(h) && py::reinterpret_borrow<py::array>(h).size() == 1)) {
    bad(what.str() + ": got " + given(h) + "; expected a number");
  }
  return numbers(h, 1, what, "a number")[0];
}

py::dict as_dict(py::handle h, const AnswerPath& what, const char* expected) {
  if (!py::isinstance<py::dict>(h)) bad(what.str() + ": got " + given(h) + "; expected " + expected);
  return py::reinterpret_borrow<py::dict>(h);
}

// Every key of d is one of `allowed`; every one of `required` is there. The lists are written
// out only for a message.
void check_keys(const py::dict& d, const AnswerPath& what, std::initializer_list<const char*> allowed,
                std::initializer_list<const char*> required, const char* hint = "") {
  const auto join = [](std::initializer_list<const char*> words) {
    std::string list;
    for (const char* w : words) list += (list.empty() ? "" : ", ") + std::string(w);
    return list;
  };
  for (auto [k, v] : d) {
    bool known = false;
    if (PyUnicode_Check(k.ptr())) {
      for (const char* a : allowed) known |= PyUnicode_CompareWithASCIIString(k.ptr(), a) == 0;
    }
    if (!known) {
      const std::string key = py::isinstance<py::str>(k) ? k.cast<std::string>() : py::repr(k).cast<std::string>();
      bad(what.str() + ": unknown key '" + key + "'; allowed: " + join(allowed));
    }
  }
  for (const char* r : required) {
    if (!d.contains(r)) bad(what.str() + ": no '" + std::string(r) + "'; it needs " + join(required) + hint);
  }
}

// An estimate: a robot's {"pose": [x, y, theta], "velocity": [vx, vy] (field frame), "omega": w,
// "cov": 3 x 3 over (x, y, theta) or None, "velocity_cov": 2 x 2 or None}, a point's {"position":
// [x, y], "velocity": [vx, vy], "cov": 2 x 2 or None, "velocity_cov": 2 x 2 or None}; None: not known yet.
ObjectEstimate estimate_from(py::handle h, bool robot, TimeNs t, const AnswerPath& what) {
  ObjectEstimate e;
  if (h.is_none()) return e;
  const py::dict d = as_dict(h, what,
                             robot ? "None or a dict with pose, velocity, omega (and cov, velocity_cov)"
                                   : "None or a dict with position, velocity (and cov, velocity_cov)");
  if (robot) {
    check_keys(d, what, {"pose", "velocity", "omega", "cov", "velocity_cov"}, {"pose", "velocity", "omega"});
  } else {
    check_keys(d, what, {"position", "velocity", "cov", "velocity_cov"}, {"position", "velocity"});
  }
  e.valid = true;
  e.data_t = t;
  if (robot) {
    const auto p = numbers(d["pose"], 3, AnswerPath{&what, "pose"}, "[x, y, theta]");
    e.pose = {{p[0], p[1]}, p[2]};
    e.omega = number(d["omega"], AnswerPath{&what, "omega"});
  } else {
    const auto p = numbers(d["position"], 2, AnswerPath{&what, "position"}, "[x, y]");
    e.pose.p = {p[0], p[1]};
  }
  const auto v = numbers(d["velocity"], 2, AnswerPath{&what, "velocity"}, "[vx, vy] in the field frame");
  e.velocity_in_field = {v[0], v[1]};
  if (d.contains("cov") && !d["cov"].is_none()) {
    const std::size_t k = robot ? 3 : 2;
    const auto c = numbers(d["cov"], k * k, AnswerPath{&what, "cov"},
                           robot ? "a 3 x 3 matrix over (x, y, theta)" : "a 2 x 2 matrix over (x, y)");
    e.has_covariance = true;
    e.covariance.xx = c[0];
    e.covariance.xy = c[1];
    e.covariance.yy = c[k + 1];
    if (robot) {
      e.covariance.xtheta = c[2];
      e.covariance.ytheta = c[5];
      e.covariance.theta = c[8];
    }
  }
  if (d.contains("velocity_cov") && !d["velocity_cov"].is_none()) {
    const auto c = numbers(d["velocity_cov"], 4, AnswerPath{&what, "velocity_cov"}, "a 2 x 2 matrix over (vx, vy)");
    if (!e.has_covariance) bad(what.str() + ": velocity_cov without cov; give the position's cov too");
    e.covariance.vxvx = c[0];
    e.covariance.vxvy = c[1];
    e.covariance.vyvy = c[3];
  }
  return e;
}

// A whole number key of a dict (a robot index, a track id).
long long index_key(py::handle k, const AnswerPath& what) {
  if (!py::isinstance<py::int_>(k) || py::isinstance<py::bool_>(k))
    bad(what.str() + ": key " + given(k) + " is not a whole number");
  return k.cast<long long>();
}

// A plugin parameter's YAML text as Python: an int, a float, True/False, a str, or a list of those.
py::object param_value(const std::string& text) {
  const auto scalar = [](const std::string& s) -> py::object {
    if (s == "true") return py::bool_(true);
    if (s == "false") return py::bool_(false);
    long long i = 0;
    auto ri = std::from_chars(s.data(), s.data() + s.size(), i);
    if (!s.empty() && ri.ec == std::errc() && ri.ptr == s.data() + s.size()) return py::int_(i);
    double x = 0;
    auto rd = std::from_chars(s.data(), s.data() + s.size(), x);
    if (!s.empty() && rd.ec == std::errc() && rd.ptr == s.data() + s.size()) return py::float_(x);
    return py::str(s);
  };
  if (text.size() >= 2 && text.front() == '[' && text.back() == ']') {
    py::list out;
    const YAML::Node n = YAML::Load(text);
    for (std::size_t i = 0; i < n.size(); ++i) out.append(scalar(n[i].Scalar()));
    return out;
  }
  return scalar(text);
}

py::dict params_dict(const PluginParams& params) {
  py::dict d;
  for (const auto& [k, v] : params) d[py::str(k)] = param_value(v);
  return d;
}

class PythonModel final : public WorldModelInterface {
 public:
  // Every call takes the interpreter's lock: the wmsim Python module runs the simulation without it.
  PythonModel(py::object cls, const WorldModelContext& c) : n_(c.setup.n_robots), self_(c.setup.self) {
    py::gil_scoped_acquire gil;
    py::dict setup;
    setup["self"] = c.setup.self;
    setup["team"] = c.setup.team_names;
    setup["landmarks"] = points(c.setup.landmarks);
    const Pose2& s = c.setup.initial_pose;
    setup["start_pose"] = vec({s.p.x, s.p.y, s.theta});
    setup["field_half_extent_lines"] = vec({c.setup.field_half_extent_lines.x, c.setup.field_half_extent_lines.y});
    setup["field_half_extent_walls"] = vec({c.setup.field_half_extent_walls.x, c.setup.field_half_extent_walls.y});
    setup["robot_radius"] = c.setup.robot_radius;
    setup["ball_radius"] = c.setup.ball_radius;
    setup["period"] = c.setup.period_s;
    setup["seed"] = c.setup.seed;
    const AssumedSensorModel& m = c.sensor_model;
    py::dict sensor;
    sensor["vision_variance_along"] = m.vision_variance_along;
    sensor["vision_variance_across"] = m.vision_variance_across;
    sensor["vision_variance_floor"] = m.vision_variance_floor;
    sensor["vision_range"] = m.vision_range;
    sensor["odometry_variance_per_metre"] = m.odometry_variance_per_metre;
    sensor["odometry_variance_per_radian"] = m.odometry_variance_per_radian;
    sensor["odometry_variance_floor"] = m.odometry_variance_floor;
    sensor["compass_sigma"] = m.compass_sigma;
    setup["sensor_model"] = sensor;
    // Its own parameters: the scenario's plugins.VARIANT section, accepted by check_params.
    setup["params"] = params_dict(c.params);
    obj_ = guarded("__init__", [&] { return cls(setup); });
  }

  ~PythonModel() override {
    py::gil_scoped_acquire gil;
    obj_ = py::object();
  }

  void on_sensor_frame(const SensorFrame& f, TeammateMessage& broadcast) override {
    py::gil_scoped_acquire gil;
    py::dict frame;
    frame["t"] = to_seconds(f.t);
    frame["odometry"] = vec({f.odometry.p.x, f.odometry.p.y, f.odometry.theta});
    frame["compass"] = f.compass;
    frame["landmarks"] = points(f.landmarks);
    frame["teammates"] = points(f.teammates);
    frame["opponents"] = points(f.opponents);
    frame["ball"] = f.ball_seen ? py::object(vec({f.ball.x, f.ball.y})) : py::object(py::none());
    py::object b = guarded("on_sensor_frame", [&] { return obj_.attr("on_sensor_frame")(frame); });
    guarded("on_sensor_frame (its broadcast)", [&] {
      const AnswerPath what{nullptr, "its answer (the broadcast)"};
      const py::dict d = as_dict(b, what, "a dict {\"pose\": [x, y, theta], \"twist\": [vx, vy, omega]}");
      check_keys(d, what, {"pose", "twist"}, {"pose", "twist"});
      const auto p = numbers(d["pose"], 3, AnswerPath{&what, "pose"}, "[x, y, theta] in the field frame");
      broadcast.pose = {{p[0], p[1]}, p[2]};
      const auto w = numbers(d["twist"], 3, AnswerPath{&what, "twist"}, "[vx, vy, omega] in the body frame");
      broadcast.twist = {{w[0], w[1]}, w[2]};
      broadcast.ball_seen = f.ball_seen;
      broadcast.ball = f.ball;
      broadcast.opponents = f.opponents;
      return py::none();
    });
  }

  void on_message(const TeammateMessage& m) override {
    py::gil_scoped_acquire gil;
    py::dict msg;
    msg["sender"] = m.sender;
    msg["t"] = to_seconds(m.stamp);
    msg["pose"] = vec({m.pose.p.x, m.pose.p.y, m.pose.theta});
    msg["twist"] = vec({m.twist.v.x, m.twist.v.y, m.twist.omega});
    msg["ball"] = m.ball_seen ? py::object(vec({m.ball.x, m.ball.y})) : py::object(py::none());
    msg["opponents"] = points(m.opponents);
    guarded("on_message", [&] { return obj_.attr("on_message")(msg); });
  }

  // A Python model's answer says which covariances it has, asked or not.
  void report(TimeNs now, bool /*with_covariance*/, Report& out) override {
    py::gil_scoped_acquire gil;
    py::object r = guarded("report", [&] { return obj_.attr("report")(to_seconds(now)); });
    guarded("report (its answer)", [&] {
      const AnswerPath what{nullptr, "its answer"};
      const py::dict d =
          as_dict(r, what, "a dict {\"self\": E, \"teammates\": {index: E}, \"ball\": B} (a forgotten return?)");
      check_keys(d, what, {"self", "teammates", "ball", "opponents"}, {"self", "teammates", "ball"},
                 " (None for what is not known yet)");
      out.self = estimate_from(d["self"], true, now, AnswerPath{&what, "self"});
      out.teammates.assign(static_cast<std::size_t>(n_), ObjectEstimate{});
      if (!d["teammates"].is_none()) {
        const AnswerPath mates{&what, "teammates"};
        for (auto [k, v] : as_dict(d["teammates"], mates, "a dict {robot index: E or None}")) {
          const long long j = index_key(k, mates);
          if (j < 0 || j >= n_) {
            bad(mates.str() + ": key " + std::to_string(j) + " is not a robot of the team; allowed: 0 to " +
                std::to_string(n_ - 1));
          }
          if (j == self_) continue;  // the robot itself: its estimate is "self"
          out.teammates[static_cast<std::size_t>(j)] = estimate_from(v, true, now, AnswerPath{&mates, nullptr, j});
        }
      }
      out.ball = estimate_from(d["ball"], false, now, AnswerPath{&what, "ball"});
      // The opponents as a set: {id: B} with B as for the ball, ids the model's own (non-negative).
      out.opponents.clear();
      if (d.contains("opponents") && !d["opponents"].is_none()) {
        const AnswerPath tracks{&what, "opponents"};
        for (auto [k, v] : as_dict(d["opponents"], tracks, "a dict {track id: B}")) {
          const long long id = index_key(k, tracks);
          if (id < 0) bad(tracks.str() + ": track id " + std::to_string(id) + " is negative");
          OpponentTrack o;
          o.id = static_cast<std::uint64_t>(id);
          o.estimate = estimate_from(v, false, now, AnswerPath{&tracks, nullptr, id});
          if (o.estimate.valid) out.opponents.push_back(o);
        }
      }
      return py::none();
    });
  }

 private:
  template <class F>
  py::object guarded(const char* call, F&& f) {
    try {
      return f();
    } catch (py::error_already_set& e) {
      throw std::runtime_error(describe(e));
    } catch (const py::cast_error& e) {
      throw PluginAnswerError(std::string(call) + " returned something else than documented: " + e.what());
    }
  }

  int n_;
  int self_;
  py::object obj_;
};

}  // namespace

void load_python_plugin(const std::string& path) {
  ensure_interpreter();
  py::dict world_models;
  try {
    py::module_ util = py::module_::import("importlib.util");
    const std::string name = "wmsim_plugin_" + std::to_string(std::hash<std::string>{}(path));
    py::object spec = util.attr("spec_from_file_location")(name, path);
    if (spec.is_none()) throw PluginError("plugin " + path + ": cannot be loaded (not a Python module)");
    py::object module = util.attr("module_from_spec")(spec);
    py::module_ sys = py::module_::import("sys");
    sys.attr("modules")[py::str(name)] = module;
    // The plugin's own folder first on sys.path, so that it imports its helper modules as a
    // script in that folder would.
    const std::string folder = py::module_::import("os.path")
                                   .attr("dirname")(py::module_::import("os.path").attr("abspath")(path))
                                   .cast<std::string>();
    py::list sys_path = sys.attr("path");
    if (!sys_path.contains(py::str(folder))) sys_path.insert(0, py::str(folder));
    spec.attr("loader").attr("exec_module")(module);
    if (!py::hasattr(module, "WORLD_MODELS") || !py::isinstance<py::dict>(module.attr("WORLD_MODELS"))) {
      throw PluginError("plugin " + path + ": not a wmsim plugin (no WORLD_MODELS dict of variant name -> class)");
    }
    if (!py::hasattr(module, "INTERFACE_VERSION")) {
      throw PluginError("plugin " + path + ": declares no INTERFACE_VERSION; this wmsim has Python plugin interface " +
                        std::to_string(kPythonPluginInterfaceVersion) + " (docs/plugins.md): set INTERFACE_VERSION = " +
                        std::to_string(kPythonPluginInterfaceVersion) + " once the module follows it");
    }
    const py::object declared = module.attr("INTERFACE_VERSION");
    if (!py::isinstance<py::int_>(declared) || declared.cast<long long>() != kPythonPluginInterfaceVersion) {
      throw PluginError("plugin " + path + ": written for Python plugin interface " +
                        py::str(declared).cast<std::string>() + ", this wmsim has " +
                        std::to_string(kPythonPluginInterfaceVersion) + " (docs/plugins.md lists what changed)");
    }
    world_models = module.attr("WORLD_MODELS");
  } catch (py::error_already_set& e) {
    throw PluginError("plugin " + path + ": cannot be loaded (" + describe(e) + ")");
  }
  for (auto [key, cls] : world_models) {
    const std::string name = py::str(key).cast<std::string>();
    py::object doc = cls.attr("__doc__");
    std::string description = doc.is_none() ? std::string("a Python world model") : py::str(doc).cast<std::string>();
    if (const auto nl = description.find('\n'); nl != std::string::npos) description.resize(nl);
    // The class lives as long as the process, as its registration does (a deque never moves its
    // elements; it is never destroyed, since that would outlive the interpreter).
    static auto* classes = new std::deque<py::object>();
    classes->push_back(py::reinterpret_borrow<py::object>(cls));
    const py::object* c = &classes->back();
    WorldModelRegistration registration{name, description,
                                        [c](const WorldModelContext& ctx) -> std::unique_ptr<WorldModelInterface> {
                                          return std::make_unique<PythonModel>(*c, ctx);
                                        }};
    // A class may check its parameters: check_params(params) raises ValueError(key, reason) for a
    // value it refuses.
    if (py::hasattr(cls, "check_params")) {
      registration.check_params = [c](const PluginParams& params) {
        py::gil_scoped_acquire gil;
        try {
          c->attr("check_params")(params_dict(params));
        } catch (py::error_already_set& e) {
          if (e.matches(PyExc_ValueError)) {
            const py::tuple args = e.value().attr("args");
            if (args.size() == 2)
              throw PluginParamError(py::str(args[0]).cast<std::string>(), py::str(args[1]).cast<std::string>());
            throw PluginParamError(
                params.empty() ? std::string() : params.begin()->first,
                args.size() == 1 ? py::str(args[0]).cast<std::string>() : py::str(e.value()).cast<std::string>());
          }
          throw std::runtime_error(describe(e));
        }
      };
    }
    register_plugin_world_model(path, std::move(registration));
  }
}

}  // namespace wmsim
