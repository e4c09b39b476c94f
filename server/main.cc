// motionq-server: serves the motion database over gRPC. See server/server_config.h for flags.
//
// SIGTERM and SIGINT are blocked in every thread and taken by a dedicated sigwait thread, which
// starts a graceful shutdown: stop accepting, give in-flight calls the grace period, then close
// the database and exit 0.
#include <pthread.h>
#include <signal.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/instruction_set.h"
#include "server/logging.h"
#include "server/process_tuning.h"
#include "server/server.h"
#include "server/server_config.h"

int main(int argc, char** argv) {
  using motionq::server::MotionqServer;
  motionq::server::TuneProcessForServing();

  // Before any thread exists, so that every thread (gRPC's included) inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  const std::vector<std::string> args(argv + 1, argv + argc);
  auto config = motionq::server::ParseServerConfig(args, motionq::ProcessEnvironment);
  if (!config.ok()) {
    std::fputs(motionq::server::ServerUsageError(config.status().message()).c_str(), stderr);
    return 2;
  }
  if (config->show_help) {
    std::fputs(motionq::server::ServerHelp().c_str(), stdout);
    return 0;
  }

  motionq::server::ConfigureLogging(config->log_format,
                                    std::make_shared<spdlog::sinks::stderr_sink_mt>(),
                                    spdlog::level::from_str(config->log_level));

  auto server = MotionqServer::Start(config->server);
  if (!server.ok()) {
    spdlog::critical("cannot start: {}", server.status().ToString());
    return 1;
  }
  motionq::server::ReleaseFreedMemory();
  spdlog::info("database {}, codebook version {}, {} clips indexed ({} kernels)",
               config->server.engine.db_path, (*server)->engine().codebook()->version,
               (*server)->engine().index().size(),
               motionq::InstructionSetName(motionq::FastestInstructionSet()));

  std::thread signal_thread([&signals, &server, grace = config->shutdown_grace] {
    int signal_number = 0;
    sigwait(&signals, &signal_number);
    spdlog::info("signal {}: shutting down (grace {} ms)", signal_number, grace.count());
    (*server)->Shutdown(grace);
  });
  (*server)->Wait();
  signal_thread.join();
  server->reset();  // closes the database
  spdlog::info("stopped");
  return 0;
}
