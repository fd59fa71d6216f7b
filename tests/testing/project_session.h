#pragma once
// A project opened from YAML text in a session, as the batch tool and the
// studio open project.yaml, for tests that run pipelines on a bundled
// preset's scenario (cut short) and look at the evaluated runs. gtest
// failures are recorded (EXPECT) so a test can ASSERT on the null result.

#include <gtest/gtest.h>

#include <cstddef>
#include <memory>
#include <string>

#include "engine/project/session.h"
#include "tests/testing/registry.h"

namespace locstudio::testing {

// Parses `yaml` as the project file `source_name` (the name errors cite)
// and opens its session on the shared registry; null, with a recorded
// failure, when either step fails.
inline std::unique_ptr<Session> OpenProjectText(const std::string& yaml, const std::string& source_name) {
  auto project = Project::Parse(yaml, source_name, *Registry());
  EXPECT_TRUE(project.ok()) << project.status().ToString();
  if (!project.ok()) return nullptr;
  auto session = Session::Open(std::move(*project), Registry());
  EXPECT_TRUE(session.ok()) << session.status().ToString();
  return session.ok() ? std::move(*session) : nullptr;
}

// Runs the session's pipeline `index`; null, with a recorded failure, when
// the run fails or has no evaluation against ground truth.
inline std::shared_ptr<const PipelineRun> RunEvaluated(Session& session, std::size_t index) {
  auto run = session.RunPipeline(index);
  EXPECT_TRUE(run.ok()) << run.status().ToString();
  if (!run.ok()) return nullptr;
  EXPECT_TRUE((*run)->evaluation.has_value()) << (*run)->evaluation_error;
  return (*run)->evaluation ? *run : nullptr;
}

}  // namespace locstudio::testing
