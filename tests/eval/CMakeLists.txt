# tests for engine/eval are added here
