#include "engine/pipeline/default_registry.h"

#include "engine/pipeline/fusion_amcl.h"
#include "engine/pipeline/lidar_odom_localizer.h"
#include "engine/pipeline/mcl_localizers.h"
#include "engine/pipeline/reloc_localizer.h"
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
  // Relocalization from the hybrid map's keyframes (Chen et al., Secs. 5-6)
  // around each filter of the MCL family; the filter's section is theirs too.
  registry.Add(RelocEntry("mcl_reloc", "MCL relocalized from the keyframe library (GIST, clusters, Scan2Map, Eq. 5)",
                          [] { return MclEntry().make_factory(); }));
  registry.Add(RelocEntry("amcl_reloc", "AMCL relocalized from the keyframe library (GIST, clusters, Scan2Map, Eq. 5)",
                          [] { return AmclEntry().make_factory(); }));
  registry.Add(RelocEntry("emcl2_reloc",
                          "EMCL2 relocalized from the keyframe library (GIST, clusters, Scan2Map, Eq. 5)",
                          [] { return Emcl2Entry().make_factory(); }));
  registry.Add(FusionAmclEntry([] { return AmclEntry().make_factory(); }));
  return registry;
}

}  // namespace locstudio
