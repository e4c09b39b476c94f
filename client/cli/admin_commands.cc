// train, stats and health.
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/cli/command.h"
#include "client/cli/exit_code.h"
#include "client/cli/proto_text.h"
#include "motionq/v1/codebook.pb.h"

namespace motionq::cli {
namespace {

using HealthStatus = grpc::health::v1::HealthCheckResponse;

struct TrainFlags {
  FilterFlags filter;
  int64_t seed = 0;
  int restarts = 0;
  int max_iterations = 0;
};

int RunTrain(CommandContext& context, const TrainFlags& flags) {
  absl::StatusOr<v1::ClipFilter> filter = ParseFilter(flags.filter);
  if (!filter.ok()) return UsageError(context, filter.status().message());
  v1::TrainCodebookRequest request;
  *request.mutable_filter() = *filter;
  request.set_seed(static_cast<uint64_t>(flags.seed));
  request.set_restarts(static_cast<uint32_t>(flags.restarts));
  request.set_max_iterations(static_cast<uint32_t>(flags.max_iterations));
  absl::StatusOr<v1::TrainCodebookResponse> response = context.client.TrainCodebook(request);
  if (!response.ok()) return ReportError(context, "train", response.status());
  if (context.json) {
    const Json json = {{"codebook_version", response->codebook_version()},
                       {"training_clips", response->training_clip_count()},
                       {"training_windows", response->training_window_count()},
                       {"requantized_clips", response->requantized_clip_count()},
                       {"log_likelihood", response->log_likelihood()}};
    context.out << JsonText(json) << "\n";
    return kExitOk;
  }
  context.out << absl::StrFormat(
      "codebook version   %d (now active)\ntraining clips     %d\ntraining windows   %d\n"
      "re-quantized clips %d\nlog-likelihood     %.6g\n",
      response->codebook_version(), response->training_clip_count(),
      response->training_window_count(), response->requantized_clip_count(),
      response->log_likelihood());
  return kExitOk;
}

absl::string_view VariantName(v1::FeatureVariant variant) {
  switch (variant) {
    case v1::FEATURE_VARIANT_RAW:
      return "raw";
    case v1::FEATURE_VARIANT_CENTERED:
      return "centered";
    case v1::FEATURE_VARIANT_CENTERED_VELOCITY:
      return "centered-velocity";
    case v1::FEATURE_VARIANT_CENTERED_VELOCITY_UNWRAPPED:
      return "centered-velocity-unwrapped";
    default:
      return "unspecified";
  }
}

int RunStats(CommandContext& context) {
  absl::StatusOr<v1::GetStatsResponse> stats = context.client.GetStats();
  if (!stats.ok()) return ReportError(context, "stats", stats.status());
  const v1::FeatureConfig& features = stats->active_codebook().features();
  const v1::TrainingSummary& training = stats->active_codebook().training();
  if (context.json) {
    const Json codebook = {{"window_seconds", features.window_seconds()},
                           {"stride_seconds", features.stride_seconds()},
                           {"feature_variant", std::string(VariantName(features.variant()))},
                           {"training_clips", training.clip_count()},
                           {"training_windows", training.window_count()}};
    const Json json = {{"clips", stats->clip_count()},
                       {"frames", stats->frame_count()},
                       {"skeletons", stats->skeleton_count()},
                       {"active_codebook_version", stats->active_codebook_version()},
                       {"codebooks", stats->codebook_count()},
                       {"database_bytes", stats->database_bytes()},
                       {"codebook", codebook}};
    context.out << JsonText(json) << "\n";
    return kExitOk;
  }
  context.out << absl::StrFormat(
      "clips            %d\nframes           %d\nskeletons        %d\n"
      "active codebook  version %d of %d stored\n"
      "  windows        %g s every %g s, %s features\n"
      "  trained on     %d clips, %d windows\n"
      "database size    %s\n",
      stats->clip_count(), stats->frame_count(), stats->skeleton_count(),
      stats->active_codebook_version(), stats->codebook_count(), features.window_seconds(),
      features.stride_seconds(), VariantName(features.variant()), training.clip_count(),
      training.window_count(), ByteSizeText(stats->database_bytes()));
  return kExitOk;
}

int RunHealth(CommandContext& context, const std::string& service) {
  absl::StatusOr<HealthStatus::ServingStatus> status = context.client.CheckHealth(service);
  if (!status.ok()) return ReportError(context, "health", status.status());
  const std::string& name = HealthStatus::ServingStatus_Name(*status);
  if (context.json) {
    context.out << JsonText({{"status", name}}) << "\n";
  } else {
    context.out << name << "\n";
  }
  return *status == HealthStatus::SERVING ? kExitOk : kExitPartialFailure;
}

}  // namespace

Command TrainCommand() {
  return {.name = "train",
          .brief = "fit a new codebook on the stored clips and switch to it",
          .usage = "train [--label L] [--subject S] [--tag K=V] [--seed N] [options]",
          .summary =
              "Fits a new codebook on the stored clips' features (all clips, or those "
              "matching the filter), re-quantizes every clip and makes it active.",
          .default_deadline = absl::Minutes(10),
          .declare = [](CLI::App& app) -> CommandRunner {
            auto flags = std::make_shared<TrainFlags>();
            AddFilterFlags(app, &flags->filter, "train only on clips");
            AddInteger(app, "--seed", &flags->seed, 0, INT64_MAX, "N",
                       "random seed of the k-means start")
                ->default_str("the server's");
            AddInteger(app, "--restarts", &flags->restarts, 0, 1000, "N", "EM restarts")
                ->default_str("the server's");
            AddInteger(app, "--max-iterations", &flags->max_iterations, 0, 1000000, "N",
                       "EM iteration cap")
                ->default_str("the server's");
            return [flags](CommandContext& context) { return RunTrain(context, *flags); };
          }};
}

Command StatsCommand() {
  return {.name = "stats",
          .brief = "show database size and the active codebook",
          .usage = "stats",
          .summary = "Shows the database's size and its active codebook.",
          .declare = [](CLI::App&) -> CommandRunner { return RunStats; }};
}

Command HealthCommand() {
  return {.name = "health",
          .brief = "check that the server is serving (exit 0 when SERVING)",
          .usage = "health [--service NAME]",
          .summary =
              "Asks the server's standard gRPC health service. Prints SERVING and exits "
              "0 when it is serving, exits 1 when it answers otherwise.",
          .default_deadline = absl::Seconds(5),
          .declare = [](CLI::App& app) -> CommandRunner {
            auto service = std::make_shared<std::string>();
            AddText(app, "--service", service.get(), "NAME",
                    "ask about one service (default: the server)");
            return [service](CommandContext& context) { return RunHealth(context, *service); };
          }};
}

}  // namespace motionq::cli
