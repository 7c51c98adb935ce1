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

test-release: build
	ctest --preset release -j $(JOBS)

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
