# tests of engine/report
