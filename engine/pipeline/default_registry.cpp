#include "engine/pipeline/default_registry.h"

#include "engine/pipeline/lidar_odom_localizer.h"
#include "engine/pipeline/mcl_localizers.h"
#include "engine/pipeline/vacf_localizer.h"
#include "engine/pipeline/vio_ekf_localizer.h"
#include "engine/pipeline/vo_localizer.h"

namespace locstudio {

LocalizerRegistry MakeDefaultRegistry() {
  LocalizerRegistry registry;
  registry.Add(MclEntry());
  registry.Add(AmclEntry());
  registry.Add(Emcl2Entry());
  registry.Add(LidarOdomEntry());
  registry.Add(VoEntry());
  registry.Add(VoOpenCvEntry());
  // The VO+IMU EKF wraps our VO, whose parameters (section "vo") it carries.
  registry.Add(VioEkfEntry([] { return VoEntry().make_factory(); }));
  // The consensus filter's inputs come from the same factories; their
  // sections (lidar_odom, mcl, emcl2, vio_ekf, vo) are its parameters too.
  registry.Add(
      VacfEntry({[] { return LidarOdomEntry().make_factory(); }, [] { return MclEntry().make_factory(); },
                 [] { return Emcl2Entry().make_factory(); }, [] { return VoEntry().make_factory(); },
                 [](VacfInputFactories::Maker make_vo) { return VioEkfEntry(std::move(make_vo)).make_factory(); }}));
  return registry;
}

}  // namespace locstudio
