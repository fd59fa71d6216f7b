#pragma once
// `study merge`: the shards of one study (folders written by RunStudy with
// --shard i/n, on one machine or many) as one study folder: their rows in
// study order, results.csv and a manifest naming the shards. The shards
// must come from the same study file (study.yaml byte for byte) and the
// same program (version and build id in manifest.json); a run key found in
// two shards must have the same results there (SameResults), and is kept
// once.

#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/study/study_file.h"
#include "engine/study/study_rows.h"

namespace locstudio {

struct StudyMergeSummary {
  std::size_t shards = 0;
  std::size_t rows = 0;
  std::size_t duplicates = 0;  // rows found in more than one shard, kept once
};

// `study`: the study the shards ran (its sha256 is checked against each
// shard's study.yaml).
Expected<StudyMergeSummary> MergeStudyShards(const Study& study, const std::vector<std::string>& dirs,
                                             const std::string& out_dir);

// The study file a study folder was run from (manifest.json's study_file).
Expected<std::string> StudyFileOf(const std::string& dir);

}  // namespace locstudio
