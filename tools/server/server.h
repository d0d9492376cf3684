// naowalk serve: naowalk's world behind rcssserver3d 0.7.3's agent port and monitor port, so that
// an unchanged SimSpark agent plays in it. One agent at a time, sync mode (a cycle runs when the
// agent's message carries (syn); during its first 5 perceptions any message runs one, as the
// server's agentaspect.cpp does), never waiting for real time; trainers on the monitor port.
//
// One cycle, after the agent's message k: its hinge velocities go to the world (which acts on
// them one step later, SimSpark's latency), the world steps 0.02 s, perception k+1 is sent and
// the monitor state after it; then the beam, the init and the trainer commands that came before
// message k act on the world, so that they show in perception k+2, one physics step later, as
// on the real server. Every connection starts a fresh world and game (time 0, BeforeKickOff,
// the noise generator from the seed): the same messages give the same perceptions, byte for byte.
// The field has SimSpark's ball (sim::WorldConfig::ball, always on here): the head camera sees
// it (B), the trainer's (ball (pos) (vel)) moves it with the other trainer commands, and the
// monitor frame reports where it is.
//
// Bad input never ends the process: a message the server cannot act on, an unknown effector,
// a joint of another type, an unknown scene, an oversized frame, an agent that closes mid-cycle
// or stays silent for agent_timeout_s: one log line naming what came and what was expected,
// then the expression is ignored or the connection closed, and the next connection is served.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "sim/world_config.h"

namespace naowalk::server {

// What an agent perceives beyond the physics, the stock server's defaults (rcssserver3d 0.7.3's
// rsg/agent/nao/naoneckhead.rsg and naosoccersim.rb) or the reference server's
// (../shared/fcp/README.md: vision every cycle, mypos/myorien on, beam noise off).
struct PerceptionSettings {
  int vision_interval = 3;        // RestrictedVisionPerceptor setInterval: a See every N-th perception
  bool sense_mypos = false;       // setSenseMyPos: (mypos X Y Z) of the head in each See
  bool sense_myorien = false;     // setSenseMyOrien: (myorien DEG) of the torso's heading
  bool vision_noise = true;       // addNoise: the head camera's noise (tools/server/vision_noise.h)
  double beam_noise_xy_m = 0.05;  // BeamNoiseXY: a beam lands uniformly within +-this
  double beam_noise_deg = 10.0;   // BeamNoiseAngle
};
PerceptionSettings StockSettings();
PerceptionSettings ReferenceSettings();

struct ServeOptions {
  std::string host = "127.0.0.1";  // the address both ports listen on
  int port = 3100;                 // agents; 0 = a free port (port() says which)
  int monitor_port = 3200;         // monitors and trainers; 0 = a free port
  sim::WorldConfig world;          // the physics (configs/world.yaml), sensor noise included
  std::string models_dir;          // holds nao_type<N>.urdf
  uint64_t seed = 0;               // sensor and beam noise
  PerceptionSettings perception;
  double agent_timeout_s = 60.0;  // an agent silent this long (wall time) is disconnected
  size_t max_message_bytes = 1 << 16;
  // Where the log lines go (default: standard error, "naowalk serve: " first).
  std::function<void(const std::string&)> log;
};

class Server {
 public:
  // Binds both ports. The world always has the ball, as the real server's field does
  // (options.world.ball.enabled is set): at rest at (0, 0, radius) when an agent connects.
  // Throws std::runtime_error naming host:port when one cannot be bound, and
  // std::invalid_argument for options out of range.
  explicit Server(ServeOptions options);
  ~Server();

  // The ports it listens on (the ones the system chose when 0 was asked).
  int port() const;
  int monitor_port() const;
  // Serves agents one after another until (killsim) arrives on the monitor port or Stop() is
  // called (from any thread). Returns the number of agents served.
  int Run();
  void Stop() { stop_ = true; }

  // The world's trajectory hash (sim::World::trajectory_hash, since its last beam or move) and
  // cycles of the last agent session, for tests and the log.
  uint64_t last_trajectory_hash() const { return last_hash_; }
  long last_cycles() const { return last_cycles_; }

  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> last_hash_{0};
  std::atomic<long> last_cycles_{0};
};

}  // namespace naowalk::server
