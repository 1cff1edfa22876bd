// aidrive._aidrive: the engine for Python (pybind11). python/aidrive/__init__.py is the public
// API over it (docs/python.md). A run loads its diagram as `aidrive run` does (the same
// loader, overrides and run record), simulates in a thread of its own with the GIL released,
// and polls Python's signal handlers meanwhile, so that Ctrl-C stops it at the next hit with
// a complete log.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <optional>
#include <thread>

#include "analysis/run_record.hpp"
#include "blocks/ai/register.hpp"
#include "blocks/generic/register.hpp"
#include "engine/csv_log.hpp"
#include "engine/errors.hpp"
#include "engine/loader.hpp"
#include "engine/plugins.hpp"
#include "engine/version.hpp"
#include "plant/register.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace aidrive;

namespace {

// The stock block types but the ROS I/O blocks (those stay in the CLI), plus the plugins
// named by `plugins` (relative to the working directory) and by the diagram's `plugins:`.
Registry make_registry(const std::vector<std::string>& plugins, const std::string& diagram) {
  Registry r;
  register_generic_blocks(r);
  register_ai_blocks(r);
  register_plant_blocks(r);
  for (const auto& p : plugins) load_plugin({p, "plugin " + p}, r);
  if (!diagram.empty())
    for (const auto& ref : diagram_plugins(diagram)) load_plugin(ref, r);
  return r;
}

// Rows into memory and, when the run has an output folder, into its log.csv.
class TeeSink : public LogSink {
 public:
  TeeSink(MemoryLog& memory, CsvLog* csv) : memory_(memory), csv_(csv) {}
  void describe(const std::vector<LogColumn>& c) override {
    memory_.describe(c);
    if (csv_) csv_->describe(c);
  }
  void header(const std::vector<std::string>& c) override {
    memory_.header(c);
    if (csv_) csv_->header(c);
  }
  void row(double t, const std::vector<double>& v) override {
    memory_.row(t, v);
    if (csv_) csv_->row(t, v);
  }
  void flush() override {
    if (csv_) csv_->flush();
  }

 private:
  MemoryLog& memory_;
  CsvLog* csv_;
};

py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// A log as the Python side takes it: column names (t first), one array per column, and
// what each column carries (name, label, unit, doc).
py::dict log_dict(const MemoryLog& log, const std::vector<LogColumn>& described) {
  py::list names, arrays, columns;
  names.append("t");
  arrays.append(to_array(log.t()));
  for (const auto& name : log.columns()) {
    names.append(name);
    arrays.append(to_array(log.column(name)));
  }
  for (const auto& c : described) columns.append(py::make_tuple(c.name, c.label, c.unit, c.doc));
  py::dict out;
  out["names"] = names;
  out["arrays"] = arrays;
  out["columns"] = columns;
  return out;
}

py::dict stats_dict(const RunStats& s) {
  py::dict d;
  d["t_end"] = s.t_end;
  d["completed"] = s.completed;
  d["interrupted"] = s.interrupted;
  d["sample_hits"] = s.sample_hits;
  d["solver_restarts"] = s.solver_restarts;
  d["rhs_evals"] = s.rhs_evals;
  d["solver_steps"] = s.solver_steps;
  d["jacobians"] = s.jacobians;
  d["linear_setups"] = s.linear_setups;
  d["blocked_setups"] = s.blocked_setups;
  d["error_test_fails"] = s.error_test_fails;
  d["convergence_fails"] = s.convergence_fails;
  d["wall_clock"] = s.wall_clock;
  d["overruns"] = s.overruns;
  d["triggered_hits"] = s.triggered_hits;
  d["max_lateness"] = s.max_lateness;
  d["reports"] = s.reports;
  return d;
}

struct RunRequest {
  std::string diagram;  ///< a file, or YAML text when `text`
  bool text = false;
  std::vector<std::string> sets, plugins;
  std::string out, command;
};

// One run, from the loaded diagram to its record: what cmd_run of the CLI does, without
// the figure, the progress line and the printing.
class Run {
 public:
  explicit Run(const RunRequest& req) : req_(req) {
    Registry registry = make_registry(req.plugins, req.text ? "" : req.diagram);
    std::vector<Override> overrides;
    for (const auto& s : req.sets) overrides.push_back(parse_override(s));
    d_ = req.text ? load_diagram_string(req.diagram, registry, overrides)
                  : load_diagram_file(req.diagram, registry, overrides);
    if (!req.out.empty()) open_output();
    try {
      sim_.emplace(*d_.diagram, d_.time);
      tee_.emplace(memory_, csv_ ? &*csv_ : nullptr);
      sim_->set_log(&*tee_, d_.log);  // InputError for a logged signal that does not exist
      sim_->set_stop_flag(&stop_);
    } catch (const std::exception& e) {
      // As the CLI: the record says how the run ended (not "running").
      finish(nullptr, dynamic_cast<const InputError*>(&e) != nullptr ? 2 : 1, e.what(),
             std::chrono::steady_clock::now());
      throw;
    }
  }

  /// Simulates (no Python here: called without the GIL). Errors are kept for the caller.
  void simulate() {
    const auto t0 = std::chrono::steady_clock::now();
    int exit_status = 0;
    std::string message;
    try {
      stats_ = sim_->run();
      if (stats_.interrupted) {
        exit_status = 130;
        message = fmt::format("interrupted at t = {:.3f} s", stats_.t_end);
      }
    } catch (const std::exception& e) {
      error_ = std::current_exception();
      exit_status = dynamic_cast<const InputError*>(&e) != nullptr ? 2 : 1;
      message = e.what();
      stats_ = sim_->stats();
    }
    try {
      finish(&stats_, exit_status, message, t0);
    } catch (const std::exception&) {
      if (!error_) error_ = std::current_exception();  // the record could not be written
    }
  }

  void stop() { stop_.store(true); }
  std::exception_ptr error() const { return error_; }
  const RunStats& stats() const { return stats_; }
  const MemoryLog& log() const { return memory_; }
  const LoadedDiagram& diagram() const { return d_; }

 private:
  void open_output() {
    std::error_code ec;
    fs::create_directories(req_.out, ec);
    if (ec)
      throw RuntimeError(
          fmt::format("cannot create output directory '{}': {}", req_.out, ec.message()));
    csv_.emplace(req_.out + "/log.csv");
    record_.command = req_.command;
    record_.source = req_.text ? "<string>" : req_.diagram;
    record_.overrides = req_.sets;
    record_.started = utc_now();
    write_run_record(req_.out + "/run.yaml", d_, record_);  // "running" until it ends
  }

  void finish(const RunStats* stats, int exit_status, const std::string& message,
              std::chrono::steady_clock::time_point t0) {
    if (!csv_) return;
    csv_->flush();
    record_.stats = stats;
    record_.exit_status = exit_status;
    record_.message = message;
    record_.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_run_record(req_.out + "/run.yaml", d_, record_);
  }

  RunRequest req_;
  LoadedDiagram d_;
  RunRecord record_;
  MemoryLog memory_;
  std::optional<CsvLog> csv_;
  std::optional<TeeSink> tee_;
  std::optional<Simulator> sim_;
  std::atomic<bool> stop_{false};
  RunStats stats_;
  std::exception_ptr error_;
};

// Runs the simulation in a thread of its own and, every `poll` seconds, takes the GIL to
// run Python's signal handlers (Ctrl-C raises KeyboardInterrupt there) and to ask
// `should_stop`; either stops the run at its next hit. Returns the Python error that
// stopped it (KeyboardInterrupt, or what `should_stop` raised), if any.
std::optional<py::error_already_set> simulate_polling(Run& run, const py::object& should_stop,
                                                      double poll) {
  std::optional<py::error_already_set> python_error;
  auto check_python = [&] {
    py::gil_scoped_acquire gil;
    if (python_error) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!should_stop.is_none() && py::bool_(should_stop())) run.stop();
    } catch (py::error_already_set& e) {
      python_error.emplace(std::move(e));
      run.stop();
    }
  };
  {
    py::gil_scoped_release no_gil;
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    std::thread worker([&] {
      run.simulate();
      std::lock_guard<std::mutex> lock(m);
      done = true;
      cv.notify_all();
    });
    const auto period = std::chrono::duration<double>(std::max(poll, 1e-3));
    std::unique_lock<std::mutex> lock(m);
    while (!cv.wait_for(lock, period, [&] { return done; })) {
      lock.unlock();
      check_python();
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  return python_error;
}

// aidrive._aidrive.run: see aidrive.run in __init__.py.
py::dict run(const std::string& diagram, bool text, const std::vector<std::string>& sets,
             const std::vector<std::string>& plugins, const std::string& out,
             const std::string& command, const py::object& should_stop, double poll) {
  RunRequest req{diagram, text, sets, plugins, out, command};
  std::optional<Run> r;
  {
    py::gil_scoped_release no_gil;
    r.emplace(req);  // loading: InputError for bad input, as the CLI's exit 2
  }
  std::optional<py::error_already_set> python_error = simulate_polling(*r, should_stop, poll);
  py::dict result = log_dict(r->log(), r->log().described());
  result["stats"] = stats_dict(r->stats());
  result["name"] = r->diagram().name;
  result["resolved"] = r->diagram().resolved;
  result["error"] = py::none();
  result["python_error"] = py::none();
  if (python_error) result["python_error"] = python_error->value();
  if (r->error()) {
    // The kind and message of the failure; __init__.py raises it with the log attached.
    try {
      std::rethrow_exception(r->error());
    } catch (const InputError& e) {
      result["error"] = py::make_tuple("input", e.what());
    } catch (const DivergenceError& e) {
      result["error"] = py::make_tuple("divergence", e.what());
    } catch (const std::exception& e) {
      result["error"] = py::make_tuple("runtime", e.what());
    }
  }
  return result;
}

py::dict read_log(const std::string& path) {
  const MemoryLog log = read_csv_log(path);
  return log_dict(log, read_log_columns(path));
}

// A YAML node as Python values: maps, lists, and plain scalars as bool, None, int or
// float where YAML's core schema reads them so (quoted scalars stay text).
py::object yaml_to_python(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      py::dict d;
      for (const auto& kv : n) d[py::str(kv.first.Scalar())] = yaml_to_python(kv.second);
      return d;
    }
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const auto& e : n) l.append(yaml_to_python(e));
      return l;
    }
    case YAML::NodeType::Scalar: {
      const std::string& s = n.Scalar();
      if (n.Tag() == "!") return py::str(s);
      if (s == "~" || s == "null" || s == "Null" || s == "NULL") return py::none();
      if (s == "true" || s == "True" || s == "TRUE") return py::bool_(true);
      if (s == "false" || s == "False" || s == "FALSE") return py::bool_(false);
      long long i = 0;
      if (YAML::convert<long long>::decode(n, i) && s.find_first_of(".eE") == std::string::npos)
        return py::int_(i);
      double v = 0;
      if (YAML::convert<double>::decode(n, v)) return py::float_(v);
      return py::str(s);
    }
    default:
      return py::none();
  }
}

py::object read_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in || fs::is_directory(path)) throw InputError(fmt::format("cannot open '{}'", path));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return yaml_to_python(YAML::Load(text));
  } catch (const YAML::ParserException& e) {
    throw yaml_syntax_error(text, path, e.msg, e.mark.line, e.mark.column);
  }
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in || fs::is_directory(path)) throw InputError(fmt::format("cannot open '{}'", path));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return csv_rows(text);
}

}  // namespace

PYBIND11_MODULE(_aidrive, m) {
  m.doc() = "aidrive's engine for Python; use the package aidrive (docs/python.md)";
  // Bad input (CLI exit 2) and runtime failure (exit 1); a divergence is a runtime failure.
  // Never destroyed: a static py::object would be released after the interpreter ended.
  static auto* input_error = new py::exception<InputError>(m, "InputError", PyExc_ValueError);
  static auto* runtime_error =
      new py::exception<RuntimeError>(m, "RuntimeError", PyExc_RuntimeError);
  static auto* divergence_error =
      new py::exception<DivergenceError>(m, "DivergenceError", runtime_error->ptr());
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error->ptr(), e.what());
    } catch (const DivergenceError& e) {
      PyErr_SetString(divergence_error->ptr(), e.what());
    } catch (const RuntimeError& e) {
      PyErr_SetString(runtime_error->ptr(), e.what());
    }
  });
  m.def("run", &run, py::arg("diagram"), py::arg("text"), py::arg("sets"), py::arg("plugins"),
        py::arg("out"), py::arg("command"), py::arg("should_stop"), py::arg("poll"));
  m.def("read_log", &read_log, py::arg("path"));
  m.def("read_yaml", &read_yaml, py::arg("path"));
  m.def("read_csv", &read_csv, py::arg("path"));
  m.def("version", [] { return version_line(); });
}
