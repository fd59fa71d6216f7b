# tests for engine/batch are added here
