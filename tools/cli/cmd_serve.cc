// naowalk serve: naowalk's world behind rcssserver3d 0.7.3's agent and monitor ports, for any
// SimSpark agent (tools/server/server.h).
#include <cstdio>

#include "tools/cli/commands.h"
#include "tools/loop/noise_file.h"
#include "tools/loop/scenario.h"
#include "tools/server/server.h"

namespace naowalk::cli {

CommandLine ServeCommandLine() {
  CommandLine c("serve", "[options]",
                "Serves one SimSpark agent at a time in naowalk's world, as rcssserver3d 0.7.3 in sync mode (the "
                "agent port, the monitor port's trainer commands; see docs/agent.md in the data directory).");
  c.AddText("host", "H", "the address to listen on (default 127.0.0.1)")
      .AddInteger("port", "P", "agent port (default 3100; 0: a free one, printed)", 0, 65535)
      .AddInteger("monitor-port", "P", "monitor and trainer port (default 3200; 0: a free one, printed)", 0, 65535)
      .AddText("config", "F", "physics YAML, a path or a name in configs/ (default: the built-in world.yaml)")
      .AddText("noise", "F", "sensor noise YAML, a path or a name in configs/ (e.g. noise_ga.yaml)")
      .AddInteger("seed", "N", "seed of the sensor and beam noise (default 0)", 0, 1LL << 62)
      .AddChoice("settings", "S",
                 "stock (rcssserver3d's own: a See every 3rd cycle with vision noise, no mypos/myorien, beam noise "
                 "0.05 m and 10 degrees) or reference (../shared/fcp/README.md: a See every cycle with mypos and "
                 "myorien, no vision or beam noise); default stock",
                 {"stock", "reference"})
      .AddInteger("vision-interval", "N", "a See every N-th perception (setInterval; 0: never), over --settings", 0,
                  1000)
      .AddFlag("sense-pose", "each See carries mypos and myorien (setSenseMyPos, setSenseMyOrien), over --settings")
      .AddChoice("vision-noise", "ON",
                 "on (the head camera's calibration offset and Gaussian noise, addNoise true) or off, over --settings",
                 {"on", "off"})
      .AddNumber("beam-noise-xy", "M", "a beam lands within +-M in x and y (BeamNoiseXY), over --settings", 0.0, 10.0)
      .AddNumber("beam-noise-deg", "D", "and within +-D in heading (BeamNoiseAngle), over --settings", 0.0, 180.0)
      .AddNumber("agent-timeout-s", "S", "an agent silent this long (wall time) is disconnected (default 60)", 0.1,
                 86400.0);
  return c;
}

int RunServe(const CommandLine& a) {
  server::ServeOptions o;
  o.host = a.String("host", o.host);
  o.port = static_cast<int>(a.Integer("port", o.port));
  o.monitor_port = static_cast<int>(a.Integer("monitor-port", o.monitor_port));
  o.world = a.Has("config") ? sim::LoadWorldConfig(ConfigOption(a, "config")) : sim::WorldConfig{};
  if (a.Has("noise")) {
    loop::Scenario unused;  // a server has no scenario: only the sensor noise applies
    loop::ApplyNoise(loop::LoadNoiseConfig(ConfigOption(a, "noise")), o.world, unused);
  }
  o.seed = static_cast<uint64_t>(a.Integer("seed", 0));
  o.perception = a.String("settings", "stock") == "reference" ? server::ReferenceSettings() : server::StockSettings();
  o.perception.vision_interval = static_cast<int>(a.Integer("vision-interval", o.perception.vision_interval));
  if (a.Flag("sense-pose")) o.perception.sense_mypos = o.perception.sense_myorien = true;
  if (a.Has("vision-noise")) o.perception.vision_noise = a.String("vision-noise", "on") == "on";
  o.perception.beam_noise_xy_m = a.Number("beam-noise-xy", o.perception.beam_noise_xy_m);
  o.perception.beam_noise_deg = a.Number("beam-noise-deg", o.perception.beam_noise_deg);
  o.agent_timeout_s = a.Number("agent-timeout-s", o.agent_timeout_s);
  o.models_dir = DataPath("models");
  server::Server s(o);
  std::printf("naowalk serve: agents on %s:%d, monitors on %s:%d\n", o.host.c_str(), s.port(), o.host.c_str(),
              s.monitor_port());
  std::fflush(stdout);
  const int served = s.Run();
  std::fprintf(stderr, "naowalk serve: ended after %d agent(s)\n", served);
  return 0;
}

}  // namespace naowalk::cli
