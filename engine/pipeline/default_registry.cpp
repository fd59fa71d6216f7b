#include "engine/pipeline/default_registry.h"

#include "engine/pipeline/lidar_odom_localizer.h"
#include "engine/pipeline/mcl_localizers.h"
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
  return registry;
}

}  // namespace locstudio
