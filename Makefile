# The two commands a new user needs; everything else is CMake.
#   make run    install what is missing, build Release, open the sample character
#   make test   install, build, run every test (and the unit tests again under ASan/UBSan)
#   make fuzz   every file reader under libFuzzer (clang): a million inputs each in process,
#               FUZZ_SECONDS each for the assimp-read formats
#   make format rewrite the C++ files as .clang-format says (make check-format only checks)
JOBS ?= $(shell nproc)
WERROR ?= OFF

.PHONY: run test deps build build-sanitize build-fuzz fuzz format check-format bench results artist clean

deps:
	@./.ci/install-deps

build: deps
	cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DANIMATE3D_WERROR=$(WERROR) > /dev/null
	cmake --build build -j $(JOBS)

# The sanitizers at -O1, as their manuals advise: the unit tests rig real meshes, which at -O0
# would take most of CI's time.
build-sanitize: deps
	cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
	  -DANIMATE3D_GUI=OFF -DANIMATE3D_SANITIZE=ON -DANIMATE3D_WERROR=$(WERROR) > /dev/null
	cmake --build build-sanitize -j $(JOBS)

run: build
	./build/bin/animate3d

# A suite that finds no tests fails; the test cases skipped on this machine are listed last.
test: build build-sanitize
	rm -f build/skipped-test-cases.txt build-sanitize/skipped-test-cases.txt
	ctest --test-dir build --output-on-failure --no-tests=error -j $(JOBS)
	ctest --test-dir build-sanitize --output-on-failure --no-tests=error -L unit -j $(JOBS)
	@./tests/list_skipped.sh build/skipped-test-cases.txt build-sanitize/skipped-test-cases.txt

# Every file reader under libFuzzer with ASan and UBSan (clang; tests/fuzz/), seeded from the
# test data: those that run in this process (OFF, OBJ, the text formats) FUZZ_RUNS inputs each, the assimp-read formats FUZZ_SECONDS each in fork mode
# (FUZZ_SECONDS_<reader> / FUZZ_RUNS_<reader> for one reader's own, FUZZ_READERS to pick
# some; FUZZ_RUNS=0 runs every reader FUZZ_SECONDS). Fails on any crash, hang, huge
# allocation, sanitizer report, or a target that did not run its budget.
FUZZ_SECONDS ?= 600
FUZZ_RUNS ?= 1000000
FUZZ_READERS ?=
build-fuzz: deps
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
	  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DANIMATE3D_FUZZ=ON > /dev/null
	cmake --build build-fuzz -j $(JOBS) --target fuzzers

fuzz: build-fuzz
	FUZZ_RUNS=$(FUZZ_RUNS) ./tests/fuzz/run_fuzzers.sh build-fuzz $(FUZZ_SECONDS) $(FUZZ_READERS)

# Benchmarks (Release): reading meshes, the skeleton pipeline against CGAL when
# libcgal-dev and libeigen3-dev are installed, and `animate3d info` against `assimp info` on
# scene files in fresh processes (see docs/benchmarks.md).
ASSIMP_MODELS ?= /usr/share/assimp/models
IMPORT_BENCH_MODELS = X/BCN_Epileptic.X FBX/animation_with_skeleton.fbx Collada/human.zae \
  SMD/WusonSMD.smd MS3D/Wuson.ms3d FBX/spider.fbx glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb \
  glTF2/BoxTextured-glTF-Binary/BoxTextured.glb glTF2/simple_skin/simple_skin.gltf
IMPORT_BENCH_MORE = PLY/Wuson.ply STL/Wuson.stl STL/Spider_ascii.stl
bench: build
	./build/bin/bench_mesh_io
	./build/bin/bench_rig
	mkdir -p build/bench-import
	./build/bin/animate3d rig build/test-data/meshes/man.off --out build/bench-import > /dev/null
	./build/bin/make_test_clip build/bench-import/man.skel build/bench-import/man-48.a3d --frames 48
	./build/bin/animate3d export build/test-data/meshes/man.off --skel build/bench-import/man.skel \
	  --weights build/bench-import/man.weights --anim build/bench-import/man-48.a3d -o build/bench-import/man.glb
	sh tests/bench/import_vs_assimp.sh build/bin/animate3d 9 \
	  $(addprefix $(ASSIMP_MODELS)/,$(IMPORT_BENCH_MODELS)) build/bench-import/man.glb \
	  $(addprefix $(ASSIMP_MODELS)/,$(IMPORT_BENCH_MORE)) build/test-data/meshes/*.off

# docs/results.md and docs/images/results/: the MRG baseline, ours and CGAL on every shared
# mesh, with pictures rendered by the app under xvfb-run (see docs/results.md).
results: build
	./tests/bench/make_results.sh

# The artist comparison (docs/benchmarks.md, "Against the artist's skeleton"): our rigs beside
# the skeletons built into Debian's assimp-testmodels characters, the tables printed and the
# pictures rendered into docs/images/artist/ under xvfb-run.
artist: build
	./tests/bench/make_artist_pictures.sh
	@cat build/artist/tables.md

format:
	clang-format -i $$(git ls-files '*.cpp' '*.h')

check-format: deps
	./.ci/check-format

clean:
	rm -rf build build-sanitize build-fuzz
