#include "processes.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <thread>
#include <stdexcept>
#include <vector>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include "cli_support.h"

namespace mjls::apps {
namespace {
core::Communicator* g_processes = nullptr;

// The exit code main() gives an exception: 2 bad input, 3 numerical failure, 1 otherwise.
int ExitCodeOf(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const SilentExit& e) {
    return e.code;
  } catch (const CLI::ParseError&) {
    return kExitBadInput;
  } catch (const std::invalid_argument&) {
    return kExitBadInput;
  } catch (const NumericalFailure&) {
    return kExitNumericalFailure;
  } catch (const YAML::Exception&) {
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error&) {
    return kExitBadInput;
  } catch (const std::system_error&) {
    return kExitNumericalFailure;  // main(): a thread could not be started
  } catch (...) {
    return 1;
  }
}

}  // namespace

core::Communicator* Processes() { return g_processes; }
void SetProcesses(core::Communicator* processes) { g_processes = processes; }
bool Reports() { return g_processes == nullptr || g_processes->rank() == 0; }

int DefaultThreads() {
  if (g_processes != nullptr) return 1;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int ResolveThreads(int requested) {
  if (requested < 0) throw BadInput("--threads: expected an integer >= 1, got " +
                                    std::to_string(requested));
  if (requested == 0) return DefaultThreads();
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (requested <= hardware) return requested;
  if (Reports())
    std::cerr << "mjls: warning: --threads " << requested << " is above the " << hardware
              << " hardware threads; using " << hardware << "\n";
  return hardware;
}

void OnReportingProcess(const std::function<void()>& step) {
  if (g_processes == nullptr) {
    step();
    return;
  }
  std::exception_ptr error;
  if (Reports()) {
    try {
      step();
    } catch (...) {
      error = std::current_exception();
    }
  }
  std::vector<long long> code{error ? ExitCodeOf(error) : 0};
  g_processes->AllReduceSum(&code);  // only rank 0 contributes
  if (error) std::rethrow_exception(error);
  if (code[0] != 0) throw SilentExit{static_cast<int>(code[0])};
}

}  // namespace mjls::apps
