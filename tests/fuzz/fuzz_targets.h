// Fuzz entry points for every reader of untrusted input. Each function takes one input, feeds
// it to a reader, checks the reader's documented contract and returns 0. A documented
// rejection (the exception type the reader's header names) is a normal return; anything else
// escaping, or a broken oracle (std::abort() after a message on stderr), is a finding.
//
// The same functions back the libFuzzer binaries (NAOWALK_FUZZ builds, see CMakeLists.txt)
// and fuzz_regression_test, which replays tests/fuzz/corpus/<target>/ and
// tests/fuzz/regressions/<target>/ in the normal build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace naowalk::fuzz {

// sim::ParseRobotModel on the bytes as URDF XML; a model that parses is put into a sim::World
// with the default WorldConfig, which is stepped 5 times. Accepts sim::ModelError,
// sim::ConfigError, std::runtime_error and std::invalid_argument from parsing and World
// construction; World::Step() must not throw.
int FuzzUrdf(const uint8_t* data, size_t size);

// sim::ParseWorldConfig; accepts sim::ConfigError. A config that parses must survive
// WorldConfigToYaml -> ParseWorldConfig with the same YAML.
int FuzzWorldConfig(const uint8_t* data, size_t size);

// loop::ParseScenario, loop::ParseWalkParams and loop::ParseNoiseConfig on the same bytes;
// accept sim::ConfigError. A parsed scenario has at least one command, in increasing time
// order; parsed walk parameters and noise survive their ToYaml -> Parse round trip unchanged.
int FuzzScenarioParams(const uint8_t* data, size_t size);

// optimize::DecodeCheckpoint on the bytes as they are, and again with the header's length and
// checksum recomputed over bytes [24, size) so that the payload parser is reached; accepts
// std::runtime_error. A decoded state re-encodes to a checkpoint that decodes to the same
// encoding.
int FuzzCheckpoint(const uint8_t* data, size_t size);

// optimize::ParseOptimizerConfig with no allowed-name list; accepts std::runtime_error. A
// parsed config survives ToYaml -> ParseOptimizerConfig with the same YAML (documented in
// optimizer_config.h).
int FuzzGaConfig(const uint8_t* data, size_t size);

// loop::ParseGoldenRun (the `naowalk walk --check` reader); accepts std::runtime_error. A
// parsed run survives GoldenRunToText -> ParseGoldenRun unchanged, bit for bit.
int FuzzGoldenRun(const uint8_t* data, size_t size);

// agent::PerceptionParser on the bytes as one server message, for robot types 0 and 4, then
// agent::SensorConversion on what it accepts. Nothing may throw; a rejection gives one line of
// error; an accepted message converts to finite readings.
int FuzzPerception(const uint8_t* data, size_t size);

// What naowalk serve reads from the network (tools/protocol/): the bytes as one payload and as
// a stream of frames, each payload read as agent messages (before the scene, types 0 and 4),
// trainer messages and perceptions of types 0 and 4. Nothing may throw; every problem is one
// line; an accepted perception survives being written and read again, byte for byte.
int FuzzServerInput(const uint8_t* data, size_t size);

// Prints "fuzz oracle: <what>" to stderr and aborts: a contract violation found by a target.
[[noreturn]] void OracleFailure(const std::string& what);

}  // namespace naowalk::fuzz

// The libFuzzer entry point for one target, compiled only into the fuzzer binaries.
#ifdef NAOWALK_FUZZ
#define NAOWALK_FUZZ_ENTRY(function)                                        \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    return naowalk::fuzz::function(data, size);                             \
  }
#else
#define NAOWALK_FUZZ_ENTRY(function)
#endif
