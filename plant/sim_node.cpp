#include "plant/sim_node.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "blocks/generic/register.hpp"
#include "engine/csv_log.hpp"
#include "engine/errors.hpp"
#include "engine/simulator.hpp"
#include "plant/register.hpp"

namespace aidrive::sim_node {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void aidrive_sim_node_on_signal(int) {
  g_stop.store(true);
}

struct Options {
  std::string file, log_dir;
  std::vector<std::string> sets;
  bool on_box = false;
};

/// Sample rate of the internal block `slot` ("plant/encoders"), or 0.
double rate_of(const Diagram& d, const std::string& slot) {
  const int s = d.find_slot(slot);
  return s < 0 ? 0.0 : d.slots[s].block->sample_time().rate;
}

bool overridden(const std::vector<Override>& o, const std::string& key) {
  for (const auto& x : o)
    if (x.key == key) return true;
  return false;
}

double number_or_zero(const YAML::Node& plant, const char* name) {
  const YAML::Node n = plant[name];
  return n && n.IsScalar() ? n.as<double>() : 0.0;
}

PlantFacts plant_facts(const LoadedDiagram& d, const std::string& file) {
  PlantFacts f;
  f.encoder_rate = rate_of(*d.diagram, "plant/encoders");
  f.imu_rate = rate_of(*d.diagram, "plant/imu");
  if (f.encoder_rate <= 0 || f.imu_rate <= 0)
    throw InputError(fmt::format(
        "{}: expected a jackal_sim block named 'plant' (with plant/encoders and plant/imu)", file));
  // The plant's entry after its include and every --set, as it ran.
  const YAML::Node plant = YAML::Load(d.resolved)["blocks"]["plant"];
  f.wheel_radius = number_or_zero(plant, "wheel_radius");
  f.wheel_separation =
      number_or_zero(plant, "wheel_separation_multiplier") * number_or_zero(plant, "track");
  return f;
}

RunStats run_until_stopped(Simulator& sim, const std::function<bool()>& alive) {
  if (!alive) return sim.run();
  std::atomic<bool> done{false};
  std::thread watch([&done, &alive] {
    while (!done.load()) {
      if (!alive()) g_stop.store(true);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  struct Join {
    std::atomic<bool>& done;
    std::thread& t;
    ~Join() {
      done.store(true);
      t.join();
    }
  } join{done, watch};
  return sim.run();
}

int run(const Spec& spec, const Options& opt) {
  Registry registry;
  register_generic_blocks(registry);
  register_plant_blocks(registry);
  spec.register_io(registry);
  std::vector<Override> o;
  for (const auto& s : opt.sets) o.push_back(parse_override(s));
  if (spec.option_overrides) spec.option_overrides(o);
  if (opt.on_box) o.push_back({"plant.on_box", "true"});
  // Loaded once to read the plant, then with what the I/O blocks take from it.
  LoadedDiagram d = load_diagram_file(opt.file, registry, o);
  const PlantFacts facts = plant_facts(d, opt.file);
  if (spec.derived)
    for (auto& x : spec.derived(facts))
      if (!overridden(o, x.key)) o.push_back(std::move(x));
  d = load_diagram_file(opt.file, registry, o);
  d.time.wall_clock = true;

  std::unique_ptr<CsvLog> log;
  Simulator sim(*d.diagram, d.time);
  if (!opt.log_dir.empty()) {
    std::filesystem::create_directories(opt.log_dir);
    log = std::make_unique<CsvLog>(opt.log_dir + "/log.csv");
    sim.set_log(log.get(), d.log);
  }
  sim.set_stop_flag(&g_stop);
  std::signal(SIGINT, aidrive_sim_node_on_signal);
  std::signal(SIGTERM, aidrive_sim_node_on_signal);
  std::cout << spec.banner(opt.file, facts) << std::endl;
  const RunStats stats = run_until_stopped(sim, spec.alive);
  std::cout << fmt::format(
      "{}: stopped at t = {:.3f} s; wall clock: {} overruns, max lateness {:.3f} ms\n",
      spec.program, stats.t_end, stats.overruns, stats.max_lateness * 1e3);
  for (const auto& line : stats.reports) std::cout << "  " << line << "\n";
  if (log) std::cout << "log: " << log->path() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv, const Spec& spec) {
  CLI::App app{spec.help};
  Options opt;
  opt.file = spec.diagram;
  app.add_option("--diagram", opt.file, "the node's diagram (default: the one built in)");
  app.add_flag("--on-box", opt.on_box, "wheels suspended: the robot does not move");
  app.add_option("--set", opt.sets,
                 "override a value of the diagram: block.param=value (repeatable)")
      ->take_all();
  app.add_option("--log", opt.log_dir, "write DIR/log.csv (the diagram's log: section)");
  if (spec.add_options) spec.add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    return run(spec, opt);
  } catch (const InputError& e) {
    std::cerr << spec.program << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << spec.program << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace aidrive::sim_node
