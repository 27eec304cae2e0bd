#include "sim/python_plugins.hpp"

#include <pybind11/embed.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdlib>
#include <deque>
#include <mutex>

#include "core/errors.hpp"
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
  std::string what = py::str(e.type().attr("__name__")).cast<std::string>() + ": " + py::str(e.value()).cast<std::string>();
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

std::vector<double> numbers(py::handle h, std::size_t n, const char* what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a = py::array_t<double>::ensure(h);
  if (!a || static_cast<std::size_t>(a.size()) != n)
    throw std::runtime_error(std::string(what) + ": expected " + std::to_string(n) + " numbers");
  return {a.data(), a.data() + n};
}

// An estimate from {"pose": [x, y, theta] | "position": [x, y], "velocity": [vx, vy], "omega": w,
// "cov": 3x3 (x, y, theta) or 2x2 (x, y), "velocity_cov": 2x2}; None: not valid.
ObjectEstimate estimate_from(py::handle h, bool robot, TimeNs t, const char* what) {
  ObjectEstimate e;
  if (h.is_none()) return e;
  py::dict d = py::reinterpret_borrow<py::dict>(h);
  e.valid = true;
  e.data_t = t;
  if (robot) {
    const auto p = numbers(d["pose"], 3, what);
    e.pose = {{p[0], p[1]}, p[2]};
    if (d.contains("omega")) e.omega = d["omega"].cast<double>();
  } else {
    const auto p = numbers(d["position"], 2, what);
    e.pose.p = {p[0], p[1]};
  }
  if (d.contains("velocity")) {
    const auto v = numbers(d["velocity"], 2, what);
    e.velocity_in_field = {v[0], v[1]};
  }
  if (d.contains("cov") && !d["cov"].is_none()) {
    const std::size_t k = robot ? 3 : 2;
    const auto c = numbers(d["cov"], k * k, what);
    e.has_covariance = true;
    e.covariance.xx = c[0];
    e.covariance.xy = c[1];
    e.covariance.yy = c[k + 1];
    if (robot) e.covariance.theta = c[8];
    if (d.contains("velocity_cov") && !d["velocity_cov"].is_none()) {
      const auto v = numbers(d["velocity_cov"], 4, what);
      e.covariance.vxvx = v[0];
      e.covariance.vxvy = v[1];
      e.covariance.vyvy = v[3];
    }
  }
  return e;
}

class PythonModel final : public WorldModelInterface {
 public:
  // Every call takes the interpreter's lock: the wmsim Python module runs the simulation without it.
  PythonModel(py::object cls, const WorldModelContext& c) : n_(c.setup.n_robots) {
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
    const SensorModelParams& m = c.params.sensor_model;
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
      py::dict d = py::reinterpret_borrow<py::dict>(b);
      const auto p = numbers(d["pose"], 3, "broadcast pose");
      broadcast.pose = {{p[0], p[1]}, p[2]};
      if (d.contains("twist")) {
        const auto w = numbers(d["twist"], 3, "broadcast twist");
        broadcast.twist = {{w[0], w[1]}, w[2]};
      }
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

  void report(TimeNs now, Report& out) override {
    py::gil_scoped_acquire gil;
    py::object r = guarded("report", [&] { return obj_.attr("report")(to_seconds(now)); });
    guarded("report (its answer)", [&] {
      py::dict d = py::reinterpret_borrow<py::dict>(r);
      out.self = d.contains("self") ? estimate_from(d["self"], true, now, "self") : ObjectEstimate{};
      out.teammates.assign(static_cast<std::size_t>(n_), ObjectEstimate{});
      if (d.contains("teammates")) {
        for (auto [k, v] : py::reinterpret_borrow<py::dict>(d["teammates"])) {
          const int j = k.cast<int>();
          if (j >= 0 && j < n_) out.teammates[static_cast<std::size_t>(j)] = estimate_from(v, true, now, "teammate");
        }
      }
      out.ball = d.contains("ball") ? estimate_from(d["ball"], false, now, "ball") : ObjectEstimate{};
      // The opponents as a set: {id: B} with B as for the ball, ids the model's own (non-negative).
      out.opponents.clear();
      if (d.contains("opponents") && !d["opponents"].is_none()) {
        for (auto [k, v] : py::reinterpret_borrow<py::dict>(d["opponents"])) {
          const long long id = k.cast<long long>();
          if (id < 0) throw std::runtime_error("report: opponent track id " + std::to_string(id) + " is negative");
          OpponentTrack o;
          o.id = static_cast<std::uint64_t>(id);
          o.estimate = estimate_from(v, false, now, "opponent track");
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
      throw std::runtime_error(std::string(call) + " returned something else than documented: " + e.what());
    }
  }

  int n_;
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
    py::module_::import("sys").attr("modules")[py::str(name)] = module;
    spec.attr("loader").attr("exec_module")(module);
    if (!py::hasattr(module, "WORLD_MODELS") || !py::isinstance<py::dict>(module.attr("WORLD_MODELS"))) {
      throw PluginError("plugin " + path + ": not a wmsim plugin (no WORLD_MODELS dict of variant name -> class)");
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
    register_plugin_world_model(path, {name, description, [c](const WorldModelContext& ctx) -> std::unique_ptr<WorldModelInterface> {
                                         return std::make_unique<PythonModel>(*c, ctx);
                                       }});
  }
}

}  // namespace wmsim
