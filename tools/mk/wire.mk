# wire + info: fuzzing and benchmarks (see tests/fuzz_wire.c, tools/bench_wire.c)
