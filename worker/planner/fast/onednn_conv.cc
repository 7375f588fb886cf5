#include "worker/planner/fast/onednn_conv.h"

#include <atomic>
#include <map>
#include <mutex>
#include <oneapi/dnnl/dnnl.hpp>
#include <tuple>

#include "worker/planner/fast/profile_scope.h"

namespace stitchlab::planner::fast {
namespace {

using dnnl::memory;
using Tag = memory::format_tag;
using Type = memory::data_type;

const dnnl::engine& Engine() {
  static const dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  return engine;
}

// Streams are per thread; with oneDNN's OpenMP runtime, execution is synchronous.
dnnl::stream& Stream() {
  thread_local dnnl::stream stream(Engine());
  return stream;
}

uint64_t NextId() {
  static std::atomic<uint64_t> next{1};
  return next.fetch_add(1);
}

memory::dims Dims(int64_t a, int64_t b, int64_t c) { return {a, b, c}; }

// One weight layout, packed from the torch tensor when another tensor or a new version of it
// comes. The tensor packed last is held, so that its TensorImpl stays its own: a weight made
// anew per call (the U-Net's upsampling phases under grad mode) could otherwise take a freed
// one's storage at version 0 and match it.
struct PackedLayout {
  memory packed;
  torch::Tensor source;
  uint32_t version = 0;
};

}  // namespace

// One pair of layouts per set of primitives, i.e. per thread (and thread count) that runs the
// layer: threads running one model side by side each pack their own copy, and the map's lock is
// held only to find it (a std::map's elements stay where they are).
struct PackedWeights::State {
  struct Layouts {
    PackedLayout forward, backward_data;
  };
  std::mutex mutex;
  std::map<uint64_t, Layouts> by_primitives;  // by Conv1dPrimitives::id()

  Layouts& For(const Conv1dPrimitives& primitives) {
    std::lock_guard<std::mutex> lock(mutex);
    return by_primitives[primitives.id()];
  }
};

PackedWeights::PackedWeights() : state_(std::make_unique<State>()) {}
PackedWeights::~PackedWeights() = default;
PackedWeights::PackedWeights(PackedWeights&&) noexcept = default;
PackedWeights& PackedWeights::operator=(PackedWeights&&) noexcept = default;

struct Conv1dPrimitives::Impl {
  memory::desc src, dst, diff_src, diff_dst, bias, user_weights;
  dnnl::convolution_forward::primitive_desc forward_pd;
  dnnl::convolution_backward_data::primitive_desc backward_data_pd;
  dnnl::convolution_backward_weights::primitive_desc backward_weights_pd;
  dnnl::convolution_forward forward;
  dnnl::convolution_backward_data backward_data;
  dnnl::convolution_backward_weights backward_weights;
  dnnl::reorder pack_forward, pack_backward_data, unpack_grad_weights;
  bool backward_data_shares_layout = false;

  // The packed weights of `layout` for `desc`, reordered from `weight` when stale.
  const memory& Pack(PackedLayout& layout, const memory::desc& desc, const dnnl::reorder& pack,
                     const torch::Tensor& weight) const {
    const uint32_t version = weight._version();
    if (layout.source.defined() &&
        layout.source.unsafeGetTensorImpl() == weight.unsafeGetTensorImpl() &&
        layout.version == version) {
      return layout.packed;
    }
    if (!layout.source.defined()) layout.packed = memory(desc, Engine());
    memory user(user_weights, Engine(), weight.data_ptr());
    pack.execute(Stream(), user, layout.packed);
    layout.source = weight;
    layout.version = version;
    return layout.packed;
  }
};

Conv1dPrimitives::Conv1dPrimitives(const ConvShape& shape)
    : shape_(shape), id_(NextId()), impl_(std::make_unique<Impl>()) {
  const Type low = shape.bf16 ? Type::bf16 : Type::f32;
  const memory::dims input = Dims(shape.batch, shape.in, shape.padded_length());
  const memory::dims output = Dims(shape.batch, shape.out, shape.length);
  const memory::dims weights = Dims(shape.out, shape.in, shape.kernel);
  const memory::dims strides = {shape.stride}, no_padding = {0};
  Impl& p = *impl_;
  p.src = memory::desc(input, low, Tag::nwc);
  p.dst = memory::desc(output, Type::f32, Tag::nwc);
  p.diff_src = memory::desc(input, Type::f32, Tag::nwc);
  p.diff_dst = memory::desc(output, low, Tag::nwc);
  p.bias = memory::desc({shape.out}, Type::f32, Tag::x);
  p.user_weights = memory::desc(weights, Type::f32, Tag::oiw);
  const memory::desc any_weights(weights, low, Tag::any);
  const memory::desc any_grad_weights(weights, Type::f32, Tag::any);
  const auto algorithm = dnnl::algorithm::convolution_direct;

  p.forward_pd = dnnl::convolution_forward::primitive_desc(
      dnnl::convolution_forward::desc(dnnl::prop_kind::forward_training, algorithm, p.src,
                                      any_weights, p.bias, p.dst, strides, no_padding, no_padding),
      Engine());
  p.backward_data_pd = dnnl::convolution_backward_data::primitive_desc(
      dnnl::convolution_backward_data::desc(algorithm, p.diff_src, any_weights, p.diff_dst, strides,
                                            no_padding, no_padding),
      Engine(), p.forward_pd);
  p.backward_weights_pd = dnnl::convolution_backward_weights::primitive_desc(
      dnnl::convolution_backward_weights::desc(algorithm, p.src, any_grad_weights, p.bias,
                                               p.diff_dst, strides, no_padding, no_padding),
      Engine(), p.forward_pd);
  p.forward = dnnl::convolution_forward(p.forward_pd);
  p.backward_data = dnnl::convolution_backward_data(p.backward_data_pd);
  p.backward_weights = dnnl::convolution_backward_weights(p.backward_weights_pd);
  p.pack_forward = dnnl::reorder(dnnl::reorder::primitive_desc(Engine(), p.user_weights, Engine(),
                                                               p.forward_pd.weights_desc()));
  p.backward_data_shares_layout = p.backward_data_pd.weights_desc() == p.forward_pd.weights_desc();
  p.pack_backward_data = dnnl::reorder(dnnl::reorder::primitive_desc(
      Engine(), p.user_weights, Engine(), p.backward_data_pd.weights_desc()));
  p.unpack_grad_weights = dnnl::reorder(dnnl::reorder::primitive_desc(
      Engine(), p.backward_weights_pd.diff_weights_desc(), Engine(), p.user_weights));
}

Conv1dPrimitives::~Conv1dPrimitives() = default;

const Conv1dPrimitives& Conv1dPrimitives::Get(const ConvShape& shape) {
  // oneDNN fixes a primitive's split of the work over threads when it creates it, so the thread
  // count is part of the key: a primitive made for one thread runs on one thread only.
  using Key = std::tuple<int64_t, int64_t, int64_t, int64_t, int64_t, bool, int64_t, int>;
  // One cache per thread: a primitive executes with its own scratchpad, which two threads
  // running it at once would share (two same-shaped models trained side by side in one worker,
  // `--slots`, corrupted each other's steps). Never shrinks: few shapes per thread.
  thread_local std::map<Key, std::unique_ptr<Conv1dPrimitives>> cache;
  const Key key{shape.batch,  shape.in,   shape.out,    shape.kernel,
                shape.length, shape.bf16, shape.stride, at::get_num_threads()};
  std::unique_ptr<Conv1dPrimitives>& entry = cache[key];
  if (!entry) {
    try {
      entry.reset(new Conv1dPrimitives(shape));
    } catch (const dnnl::error& error) {
      // As a LibTorch error, which the trainer and runners report as a failed step.
      TORCH_CHECK(false, "oneDNN has no convolution for ", shape.in, "->", shape.out, " kernel ",
                  shape.kernel, " stride ", shape.stride,
                  shape.bf16 ? " in bfloat16" : " in float32", ": ", error.what());
    }
  }
  return *entry;
}

void Conv1dPrimitives::Forward(const void* input, const torch::Tensor& weight,
                               const torch::Tensor& bias, PackedWeights& packed,
                               float* output) const {
  STITCHLAB_PROFILE_SCOPE("fast::conv_forward");
  const Impl& p = *impl_;
  const memory& weights = p.Pack(packed.state_->For(*this).forward, p.forward_pd.weights_desc(),
                                 p.pack_forward, weight);
  memory src(p.src, Engine(), const_cast<void*>(input));
  memory b(p.bias, Engine(), bias.data_ptr());
  memory dst(p.dst, Engine(), output);
  p.forward.execute(
      Stream(),
      {{DNNL_ARG_SRC, src}, {DNNL_ARG_WEIGHTS, weights}, {DNNL_ARG_BIAS, b}, {DNNL_ARG_DST, dst}});
}

void Conv1dPrimitives::BackwardData(const void* grad_output, const torch::Tensor& weight,
                                    PackedWeights& packed, float* grad_input) const {
  STITCHLAB_PROFILE_SCOPE("fast::conv_backward_data");
  const Impl& p = *impl_;
  PackedWeights::State::Layouts& layouts = packed.state_->For(*this);
  const memory& weights =
      p.backward_data_shares_layout
          ? p.Pack(layouts.forward, p.forward_pd.weights_desc(), p.pack_forward, weight)
          : p.Pack(layouts.backward_data, p.backward_data_pd.weights_desc(), p.pack_backward_data,
                   weight);
  memory diff_dst(p.diff_dst, Engine(), const_cast<void*>(grad_output));
  memory diff_src(p.diff_src, Engine(), grad_input);
  p.backward_data.execute(
      Stream(),
      {{DNNL_ARG_DIFF_DST, diff_dst}, {DNNL_ARG_WEIGHTS, weights}, {DNNL_ARG_DIFF_SRC, diff_src}});
}

void Conv1dPrimitives::BackwardWeights(const void* input, const void* grad_output,
                                       torch::Tensor& grad_weight, torch::Tensor& grad_bias) const {
  STITCHLAB_PROFILE_SCOPE("fast::conv_backward_weights");
  const Impl& p = *impl_;
  memory src(p.src, Engine(), const_cast<void*>(input));
  memory diff_dst(p.diff_dst, Engine(), const_cast<void*>(grad_output));
  memory diff_bias(p.bias, Engine(), grad_bias.data_ptr());
  const bool plain = p.backward_weights_pd.diff_weights_desc() == p.user_weights;
  memory user(p.user_weights, Engine(), grad_weight.data_ptr());
  memory diff_weights = plain ? user : memory(p.backward_weights_pd.diff_weights_desc(), Engine());
  p.backward_weights.execute(Stream(), {{DNNL_ARG_SRC, src},
                                        {DNNL_ARG_DIFF_DST, diff_dst},
                                        {DNNL_ARG_DIFF_WEIGHTS, diff_weights},
                                        {DNNL_ARG_DIFF_BIAS, diff_bias}});
  if (!plain) p.unpack_grad_weights.execute(Stream(), diff_weights, user);
}

}  // namespace stitchlab::planner::fast
