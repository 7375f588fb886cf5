#include "worker/planner/models/model_factory.h"

#include <algorithm>
#include <mutex>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "worker/planner/fast/fast_chi_unet.h"
#include "worker/planner/fast/fast_dit.h"
#include "worker/planner/fast/fast_eqnet.h"
#include "worker/planner/fast/fast_unet.h"
#include "worker/planner/models/neighbour_conditioned.h"

namespace stitchlab::planner {
namespace {

absl::Status Invalid(const std::string& message) { return absl::InvalidArgumentError(message); }

absl::Status CheckTimeEmbedding(const char* model, int64_t e) {
  if (e <= 0 || e % 2 != 0) {
    return Invalid(absl::StrCat(model, ": time_embedding_dim ", e, " must be positive and even"));
  }
  return absl::OkStatus();
}

absl::Status CheckFourierFeatures(const char* model, int64_t k) {
  if (k < 0) {
    return Invalid(absl::StrCat(model, ": fourier_features ", k, " must be >= 0"));
  }
  return absl::OkStatus();
}

absl::Status CheckEqNet(const EqNetOptions& o, int64_t horizon) {
  if (o.channels <= 0) return Invalid(absl::StrCat("eqnet: channels ", o.channels, " must be > 0"));
  if (o.depth < 0) return Invalid(absl::StrCat("eqnet: depth ", o.depth, " must be >= 0"));
  if (o.kernel_expansion_rate <= 0) {
    return Invalid(
        absl::StrCat("eqnet: kernel_expansion_rate ", o.kernel_expansion_rate, " must be > 0"));
  }
  if (o.base_kernel <= 0 || o.base_kernel % 2 == 0) {
    return Invalid(absl::StrCat("eqnet: base_kernel ", o.base_kernel, " must be odd and > 0"));
  }
  if (absl::Status s = CheckFourierFeatures("eqnet", o.fourier_features); !s.ok()) return s;
  const std::vector<int64_t> kernels = EqNetKernels(o);
  const int64_t pad = (*std::max_element(kernels.begin(), kernels.end()) - 1) / 2;
  if (o.padding == Padding::kCircular && horizon < pad) {
    return Invalid(absl::StrCat("eqnet: horizon ", horizon, " must be >= the largest padding ", pad,
                                " for circular padding"));
  }
  return CheckTimeEmbedding("eqnet", o.time_embedding_dim);
}

absl::Status CheckUNet(const UNetOptions& o, int64_t horizon) {
  if (o.model_dim <= 0 || o.model_dim % 8 != 0) {
    return Invalid(
        absl::StrCat("unet: model_dim ", o.model_dim, " must be a positive multiple of 8"));
  }
  if (o.dim_mults.empty()) return Invalid("unet: dim_mults must not be empty");
  for (int64_t m : o.dim_mults) {
    if (m <= 0) return Invalid(absl::StrCat("unet: dim_mults entry ", m, " must be > 0"));
  }
  if (absl::Status s = CheckFourierFeatures("unet", o.fourier_features); !s.ok()) return s;
  if (o.kernel_size <= 0 || o.kernel_size % 2 == 0) {
    return Invalid(absl::StrCat("unet: kernel_size ", o.kernel_size, " must be odd and > 0"));
  }
  const int64_t factor = int64_t{1} << (o.dim_mults.size() - 1);
  if (horizon % factor != 0) {
    return Invalid(absl::StrCat("unet: horizon ", horizon, " must be divisible by ", factor, " (",
                                o.dim_mults.size(), " levels)"));
  }
  return CheckTimeEmbedding("unet", o.time_embedding_dim);
}

absl::Status CheckDiT(const DiTOptions& o) {
  if (o.d_model <= 0 || o.d_model % 2 != 0) {
    return Invalid(absl::StrCat("dit: d_model ", o.d_model, " must be positive and even"));
  }
  if (o.depth < 0) return Invalid(absl::StrCat("dit: depth ", o.depth, " must be >= 0"));
  if (o.heads <= 0 || o.d_model % o.heads != 0) {
    return Invalid(absl::StrCat("dit: heads ", o.heads, " must divide d_model ", o.d_model));
  }
  if (absl::Status s = CheckFourierFeatures("dit", o.fourier_features); !s.ok()) return s;
  return CheckTimeEmbedding("dit", o.time_embedding_dim);
}

absl::Status CheckChiUNet(const ChiUNetOptions& o, int64_t horizon) {
  if (o.model_dim <= 0 || o.model_dim % 8 != 0) {
    return Invalid(
        absl::StrCat("chi_unet: model_dim ", o.model_dim, " must be a positive multiple of 8"));
  }
  if (o.dim_mults.empty()) return Invalid("chi_unet: dim_mults must not be empty");
  for (int64_t m : o.dim_mults) {
    if (m <= 0) return Invalid(absl::StrCat("chi_unet: dim_mults entry ", m, " must be > 0"));
  }
  if (o.kernel_size <= 0 || o.kernel_size % 2 == 0) {
    return Invalid(absl::StrCat("chi_unet: kernel_size ", o.kernel_size, " must be odd and > 0"));
  }
  if (absl::Status s = CheckFourierFeatures("chi_unet", o.fourier_features); !s.ok()) return s;
  if (o.observation_states < 0) {
    return Invalid(
        absl::StrCat("chi_unet: observation_states ", o.observation_states, " must be >= 0"));
  }
  const int64_t factor = int64_t{1} << (o.dim_mults.size() - 1);
  if (horizon % factor != 0) {
    return Invalid(absl::StrCat("chi_unet: horizon ", horizon, " must be divisible by ", factor,
                                " (", o.dim_mults.size(), " levels)"));
  }
  return CheckTimeEmbedding("chi_unet", o.time_embedding_dim);
}

template <typename Options>
Options WithTimeEmbedding(Options options, const ModelOptions& model) {
  if (model.time_embedding_dim > 0) options.time_embedding_dim = model.time_embedding_dim;
  options.integer_time_embedding = model.integer_time_embedding;
  return options;
}

}  // namespace

namespace {

// LibTorch's global generator initialises every module's weights. Jobs that run side by side in
// one worker (`stitchlab-worker --slots`) build their models from it under this lock, so a
// model's initial weights depend on its seed alone, never on what another job draws meanwhile.
std::mutex& GlobalGeneratorMutex() {
  static std::mutex mutex;
  return mutex;
}

absl::StatusOr<std::shared_ptr<DenoiserImpl>> BuildDenoiser(const ModelOptions& options,
                                                            int64_t state_dim, int64_t horizon);

}  // namespace

absl::StatusOr<std::shared_ptr<DenoiserImpl>> MakeDenoiser(const ModelOptions& options,
                                                           int64_t state_dim, int64_t horizon) {
  std::lock_guard<std::mutex> lock(GlobalGeneratorMutex());
  return BuildDenoiser(options, state_dim, horizon);
}

absl::StatusOr<std::shared_ptr<DenoiserImpl>> MakeSeededDenoiser(const ModelOptions& options,
                                                                 int64_t state_dim, int64_t horizon,
                                                                 uint64_t seed) {
  std::lock_guard<std::mutex> lock(GlobalGeneratorMutex());
  torch::manual_seed(seed);
  return BuildDenoiser(options, state_dim, horizon);
}

namespace {

absl::StatusOr<std::shared_ptr<DenoiserImpl>> BuildBackbone(const ModelOptions& options,
                                                            int64_t state_dim, int64_t horizon);

absl::StatusOr<std::shared_ptr<DenoiserImpl>> BuildDenoiser(const ModelOptions& options,
                                                            int64_t state_dim, int64_t horizon) {
  const int64_t n = options.neighbour_overlap;
  if (n == 0) return BuildBackbone(options, state_dim, horizon);
  if (n < 0 || 2 * n > horizon) {
    return Invalid(absl::StrCat("model: neighbour_overlap ", n, " must be in [0, horizon / 2] (",
                                horizon, " states)"));
  }
  if (options.architecture == Architecture::kChiUNet &&
      (options.chi_unet.observation_states > 0 || options.chi_unet.goal_condition)) {
    return Invalid(
        "chi_unet: a chunk network (neighbour_overlap) reads its neighbours, not an observation "
        "history or a goal");
  }
  absl::StatusOr<std::shared_ptr<DenoiserImpl>> backbone =
      BuildBackbone(options, state_dim, horizon + 2 * n);
  if (!backbone.ok()) return backbone.status();
  return std::static_pointer_cast<DenoiserImpl>(
      std::make_shared<NeighbourConditionedImpl>(*std::move(backbone), n));
}

absl::StatusOr<std::shared_ptr<DenoiserImpl>> BuildBackbone(const ModelOptions& options,
                                                            int64_t state_dim, int64_t horizon) {
  if (state_dim <= 0) return Invalid(absl::StrCat("model: state_dim ", state_dim, " must be > 0"));
  if (horizon <= 0) return Invalid(absl::StrCat("model: horizon ", horizon, " must be > 0"));
  if (options.time_embedding_dim < 0) {
    return Invalid(absl::StrCat("model: time_embedding_dim ", options.time_embedding_dim,
                                " must be >= 0 (0: the architecture's default)"));
  }
  try {
    switch (options.architecture) {
      case Architecture::kEqNet: {
        const EqNetOptions o = WithTimeEmbedding(options.eqnet, options);
        if (absl::Status s = CheckEqNet(o, horizon); !s.ok()) return s;
        if (options.kernels == Kernels::kFast && HasFastPath(options, state_dim)) {
          return std::static_pointer_cast<DenoiserImpl>(
              std::make_shared<FastEqNetImpl>(o, state_dim));
        }
        return std::static_pointer_cast<DenoiserImpl>(std::make_shared<EqNetImpl>(o, state_dim));
      }
      case Architecture::kUNet: {
        const UNetOptions o = WithTimeEmbedding(options.unet, options);
        if (absl::Status s = CheckUNet(o, horizon); !s.ok()) return s;
        if (options.kernels == Kernels::kFast && HasFastPath(options, state_dim)) {
          return std::static_pointer_cast<DenoiserImpl>(
              std::make_shared<FastUNetImpl>(o, state_dim));
        }
        return std::static_pointer_cast<DenoiserImpl>(std::make_shared<UNetImpl>(o, state_dim));
      }
      case Architecture::kChiUNet: {
        ChiUNetOptions o = options.chi_unet;
        if (options.time_embedding_dim > 0) o.time_embedding_dim = options.time_embedding_dim;
        if (options.integer_time_embedding) {
          return Invalid(
              "chi_unet: integer_time_embedding is not offered (its embedding is positional)");
        }
        if (absl::Status s = CheckChiUNet(o, horizon); !s.ok()) return s;
        if (options.kernels == Kernels::kFast && HasFastPath(options, state_dim)) {
          return std::static_pointer_cast<DenoiserImpl>(
              std::make_shared<FastChiUNetImpl>(o, state_dim));
        }
        return std::static_pointer_cast<DenoiserImpl>(std::make_shared<ChiUNetImpl>(o, state_dim));
      }
      case Architecture::kDiT: {
        const DiTOptions o = WithTimeEmbedding(options.dit, options);
        if (absl::Status s = CheckDiT(o); !s.ok()) return s;
        if (options.kernels == Kernels::kFast && HasFastPath(options, state_dim)) {
          return std::static_pointer_cast<DenoiserImpl>(
              std::make_shared<FastDiTImpl>(o, state_dim, horizon));
        }
        return std::static_pointer_cast<DenoiserImpl>(
            std::make_shared<DiTImpl>(o, state_dim, horizon));
      }
    }
  } catch (const c10::Error& e) {
    return absl::InternalError(
        absl::StrCat("model: LibTorch failed building the network: ", e.what_without_backtrace()));
  }
  return Invalid("model: unknown architecture");
}

}  // namespace

bool HasFastPath(const ModelOptions& options, int64_t state_dim) {
  if (options.architecture == Architecture::kUNet || options.architecture == Architecture::kDiT ||
      options.architecture == Architecture::kChiUNet) {
    return true;
  }
  if (options.architecture != Architecture::kEqNet) return false;
  // A block whose input and output widths agree adds its input back. The fast path assumes that
  // of the hidden blocks only: the first block must widen (else it would carry both the residual
  // and the positional encoding), and the final block must narrow.
  const EqNetOptions& o = options.eqnet;
  return state_dim * (1 + 2 * o.fourier_features) != o.channels && state_dim != o.channels;
}

bool DataParallelPays(const ModelOptions& options, int64_t state_dim) {
  if (options.kernels != Kernels::kFast) return false;
  return options.architecture != Architecture::kEqNet || HasFastPath(options, state_dim);
}

int64_t CountParameters(const torch::nn::Module& module) {
  int64_t count = 0;
  for (const torch::Tensor& p : module.parameters()) {
    if (p.requires_grad()) count += p.numel();
  }
  return count;
}

}  // namespace stitchlab::planner
