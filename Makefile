# The two commands a newcomer needs: `make demo` and `make test`. Everything else is a helper.
JOBS ?= $(shell nproc)
RELEASE := build/release

.PHONY: all deps build test test-release test-asan demo bench clean

all: build

deps:
	@bash deploy/install-deps.sh

build: deps
	cmake --preset release >/dev/null
	cmake --build --preset release -j $(JOBS)

# One more test than cores: several integration tests spend most of their time waiting (a Slurm
# time limit is at least a minute, servers wait on their children), so a spare slot keeps both
# cores busy.
TEST_JOBS ?= $(shell echo $$(( $(JOBS) + 1 )))

test-release: build
	ctest --preset release -j $(TEST_JOBS)

# The unit tests again under AddressSanitizer + UndefinedBehaviorSanitizer (slow and
# integration tests excluded: the release run covers them).
test-asan: deps
	cmake --preset asan >/dev/null
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS)

test: test-release test-asan

demo: build
	@bash deploy/demo.sh $(RELEASE)

bench: build
	@bash bench/run_all.sh $(RELEASE)

clean:
	rm -rf build var
