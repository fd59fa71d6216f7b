// The native dataset's PNG encoder (EncodePngFast, native_dataset_png.h)
// against the packaged deflaters on what it encodes: one noisy simulated
// RGB-D frame (dynamic-corridor at t = 30 s, 640 x 480; argument 0 = the
// colour image, 1 = the 16-bit depth image), whole PNG files in memory.
//   Png0_*: no compression (level 0): EncodePngFast (libdeflate level 0
//           since this benchmark showed it faster than the stored-block
//           writer we had), zlib level 0, libdeflate level 0, each over
//           unfiltered rows.
//   Png1_*: level 1: our literal-only Huffman coder, zlib Z_HUFFMAN_ONLY,
//           libdeflate level 1 (with matching), all over our filtered rows.
// Counter "bytes" is the PNG size. Medians over repetitions:
//   bench_png_deflate --benchmark_repetitions=9 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <libdeflate.h>
#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/native_dataset_png.h"
#include "engine/render/offscreen_context.h"
#include "engine/sim/camera_sim.h"
#include "engine/sim/robot_motion.h"
#include "engine/sim/simulator.h"

namespace locstudio {
namespace {

const RgbdFrame& Frame() {
  static const RgbdFrame frame = [] {
    const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
    const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_PNG_BENCH_SOURCE_DIR;
    auto sc = LoadScenarioFile((root / "projects/dynamic-corridor/scenario.yaml").string());
    if (!sc.ok()) {
      std::fprintf(stderr, "%s\n", sc.status().ToString().c_str());
      std::exit(1);
    }
    const World world = BuildWorld(*sc).value();
    static auto ctx = OffscreenContext::Create(1, 1).value();
    if (!ctx->MakeCurrent().ok()) std::exit(1);
    auto cam = CameraSim::Create(sc->camera, world, "textured", 1, 2, OffscreenContext::GetProcFn()).value();
    return cam->Capture(0, RobotMotion::Plan(*sc).PoseAt(30.0), {}).value();
  }();
  return frame;
}

const Image& FrameImage(const benchmark::State& state) {
  return state.range(0) == 0 ? **Frame().Rgb() : **Frame().Depth();
}

void Put32(std::string* out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                     static_cast<char>(v)};
  out->append(b, 4);
}

void PutChunk(std::string* out, const char type[4], const unsigned char* data, std::size_t size) {
  Put32(out, static_cast<std::uint32_t>(size));
  const std::size_t start = out->size();
  out->append(type, 4);
  if (size > 0) out->append(reinterpret_cast<const char*>(data), size);
  Put32(out, static_cast<std::uint32_t>(
                 crc32(0L, reinterpret_cast<const Bytef*>(out->data() + start), static_cast<uInt>(size + 4))));
}

// A PNG around one zlib stream of `raw` (scanlines with filter bytes).
void Wrap(const Image& image, const std::vector<unsigned char>& zlib_stream, std::string* png) {
  unsigned char ihdr[13] = {};
  for (int i = 0; i < 4; ++i) {
    ihdr[i] = static_cast<unsigned char>(static_cast<unsigned>(image.width) >> (24 - 8 * i));
    ihdr[4 + i] = static_cast<unsigned char>(static_cast<unsigned>(image.height) >> (24 - 8 * i));
  }
  ihdr[8] = image.type == PixelType::kU16 ? 16 : 8;
  ihdr[9] = image.channels == 3 ? 2 : 0;
  png->assign("\x89PNG\r\n\x1a\n", 8);
  PutChunk(png, "IHDR", ihdr, sizeof(ihdr));
  PutChunk(png, "IDAT", zlib_stream.data(), zlib_stream.size());
  PutChunk(png, "IEND", nullptr, 0);
}

// Rows with filter byte 0 (none), 16-bit samples big-endian.
void UnfilteredRows(const Image& image, std::vector<unsigned char>* raw) {
  const bool sixteen = image.type == PixelType::kU16;
  const std::size_t row = (sixteen ? 2u : 1u) * static_cast<std::size_t>(image.channels * image.width);
  raw->resize((row + 1) * static_cast<std::size_t>(image.height));
  for (std::size_t y = 0; y < static_cast<std::size_t>(image.height); ++y) {
    unsigned char* dst = raw->data() + y * (row + 1);
    const unsigned char* src = image.data.data() + y * row;
    dst[0] = 0;
    if (!sixteen) {
      std::memcpy(dst + 1, src, row);
      continue;
    }
    for (std::size_t i = 0; i < row; i += 2) dst[1 + i] = src[i + 1], dst[2 + i] = src[i];
  }
}

void Zlib(const std::vector<unsigned char>& raw, int level, int strategy, std::vector<unsigned char>* out) {
  z_stream zs{};
  deflateInit2(&zs, level, Z_DEFLATED, 15, 8, strategy);
  out->resize(deflateBound(&zs, static_cast<uLong>(raw.size())));
  zs.next_in = const_cast<unsigned char*>(raw.data());
  zs.avail_in = static_cast<uInt>(raw.size());
  zs.next_out = out->data();
  zs.avail_out = static_cast<uInt>(out->size());
  deflate(&zs, Z_FINISH);
  out->resize(zs.total_out);
  deflateEnd(&zs);
}

void Libdeflate(libdeflate_compressor* c, const std::vector<unsigned char>& raw, std::vector<unsigned char>* out) {
  out->resize(libdeflate_zlib_compress_bound(c, raw.size()));
  out->resize(libdeflate_zlib_compress(c, raw.data(), raw.size(), out->data(), out->size()));
}

void Ours(benchmark::State& state, int level) {
  const Image& image = FrameImage(state);
  std::string png;
  for (auto _ : state) {
    if (!EncodePngFast(image, level, &png).ok()) state.SkipWithError("encode failed");
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(png.size());
}

// `level0`: unfiltered rows (level 0), else our filtered rows; then `pack`.
template <typename Pack>
void Library(benchmark::State& state, bool level0, Pack&& pack) {
  const Image& image = FrameImage(state);
  std::vector<unsigned char> raw, packed;
  std::string png;
  for (auto _ : state) {
    level0 ? UnfilteredRows(image, &raw) : FilterPngScanlines(image, &raw);
    pack(raw, &packed);
    Wrap(image, packed, &png);
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(png.size());
}

void BM_Png0_Ours(benchmark::State& state) { Ours(state, 0); }
void BM_Png0_Zlib(benchmark::State& state) {
  Library(state, true, [](const auto& raw, auto* out) { Zlib(raw, 0, Z_DEFAULT_STRATEGY, out); });
}
void BM_Png0_Libdeflate(benchmark::State& state) {
  std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> c(libdeflate_alloc_compressor(0),
                                                                             libdeflate_free_compressor);
  Library(state, true, [&](const auto& raw, auto* out) { Libdeflate(c.get(), raw, out); });
}
void BM_Png1_Ours(benchmark::State& state) { Ours(state, 1); }
void BM_Png1_ZlibHuffmanOnly(benchmark::State& state) {
  Library(state, false, [](const auto& raw, auto* out) { Zlib(raw, 1, Z_HUFFMAN_ONLY, out); });
}
void BM_Png1_Libdeflate(benchmark::State& state) {
  std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> c(libdeflate_alloc_compressor(1),
                                                                             libdeflate_free_compressor);
  Library(state, false, [&](const auto& raw, auto* out) { Libdeflate(c.get(), raw, out); });
}

BENCHMARK(BM_Png0_Ours)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Png0_Zlib)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Png0_Libdeflate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Png1_Ours)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Png1_ZlibHuffmanOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Png1_Libdeflate)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
