#include "engine/io/native_dataset_frame_writer.h"

#include <filesystem>
#include <set>
#include <vector>

#include "engine/io/image_io.h"
#include "engine/io/native_dataset_image_queue.h"
#include "engine/io/native_dataset_layout.h"
#include "engine/io/native_dataset_rows.h"
#include "engine/io/native_dataset_staging.h"

namespace locstudio {

namespace {

namespace fs = std::filesystem;
namespace nl = native_layout;

}  // namespace

struct NativeDatasetFrameWriter::State {
  std::string folder;
  std::unique_ptr<PublishedOutput> output;  // removes the staging folder unless published
  NativeDatasetWriteOptions options;
  std::set<std::string> used_names;  // the image names given so far
  bool finished = false;
  std::unique_ptr<native_internal::ImageQueue> images;  // before `output` goes
};

NativeDatasetFrameWriter::NativeDatasetFrameWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}

NativeDatasetFrameWriter::~NativeDatasetFrameWriter() { StopWorkers(); }

Expected<std::unique_ptr<NativeDatasetFrameWriter>> NativeDatasetFrameWriter::Open(
    const std::string& folder, const NativeDatasetWriteOptions& options) {
  std::error_code ec;
  auto state = std::make_unique<State>();
  state->folder = folder;
  LS_ASSIGN_OR_RETURN(state->output, PublishedOutput::Begin(folder, PublishedOutput::Start::kCopyOfCurrent));
  state->options = options;
  for (const char* sub : {nl::kRgbFolder, nl::kDepthFolder}) {
    fs::create_directories(fs::path(state->output->staging()) / sub, ec);
    if (ec) return IoError(folder + ": cannot create the dataset folder: " + ec.message());
  }
  state->images =
      std::make_unique<native_internal::ImageQueue>(folder, state->output->staging(), options.png_compression);
  return std::unique_ptr<NativeDatasetFrameWriter>(new NativeDatasetFrameWriter(std::move(state)));
}

void NativeDatasetFrameWriter::StopWorkers() {
  if (state_->images) (void)state_->images->Close();
}

Status NativeDatasetFrameWriter::Add(RgbdFrame* frame) {
  State& s = *state_;
  if (s.images->closed()) return InvalidArgument(s.folder + ": frame added after Finish");
  // The names the dataset writer gives the frame's images (it names an image
  // it has in memory or by path).
  std::string rgb, depth;
  if (frame->HasRgbBuffer() || !frame->rgb_path.empty()) {
    rgb = native_internal::UniqueImageName(nl::kRgbFolder, frame->stamp, &s.used_names);
  }
  if (frame->HasDepthBuffer() || !frame->depth_path.empty()) {
    depth = native_internal::UniqueImageName(nl::kDepthFolder, frame->depth_stamp, &s.used_names);
  }
  const bool rgb_in_memory = rgb.empty() || frame->HasRgbBuffer();
  const bool depth_in_memory = depth.empty() || frame->HasDepthBuffer();
  if (!rgb_in_memory || !depth_in_memory || (rgb.empty() && depth.empty())) return s.images->Error();
  RgbdFrame replaced;
  replaced.stamp = frame->stamp;
  replaced.depth_stamp = frame->depth_stamp;
  replaced.SetLoader(MakeFileImageLoader());
  std::shared_ptr<const Image> rgb_image, depth_image;
  if (!rgb.empty()) {
    LS_ASSIGN_OR_RETURN(rgb_image, frame->Rgb());
    replaced.rgb_path = (fs::path(s.folder) / rgb).string();
  }
  if (!depth.empty()) {
    LS_ASSIGN_OR_RETURN(depth_image, frame->Depth());
    replaced.depth_path = (fs::path(s.folder) / depth).string();
  }
  *frame = std::move(replaced);
  if (rgb_image) LS_RETURN_IF_ERROR(s.images->Add(rgb, std::move(rgb_image)));
  if (depth_image) LS_RETURN_IF_ERROR(s.images->Add(depth, std::move(depth_image)));
  return Status::Ok();
}

std::function<Status(RgbdFrame*)> NativeDatasetFrameWriter::Sink() {
  return [this](RgbdFrame* frame) { return Add(frame); };
}

Status NativeDatasetFrameWriter::Finish(const SensorLog& log, const ProgressFn& progress) {
  State& s = *state_;
  if (s.finished || s.images->closed()) return InvalidArgument(s.folder + ": the dataset write was already finished");
  ReportProgress(progress, 0.0, "writing images");
  LS_RETURN_IF_ERROR(s.images->Close());
  s.finished = true;
  native_internal::Prestaged written{s.images->written()};
  return native_internal::WriteNativeDatasetStaged(s.folder, log, s.options, progress, &written, s.output.get());
}

}  // namespace locstudio
