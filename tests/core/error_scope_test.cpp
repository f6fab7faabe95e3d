// WebGPU's error model: scopes, filters, the uncaptured-error callback, and the C++ default.
#include "support/render_helpers.hpp"

#include <catch2/catch.hpp>

using namespace tessera;

TEST_CASE("error scopes capture the first matching error", "[errors]") {
  auto d = createDevice();
  d->pushErrorScope(ErrorFilter::Validation);
  d->createBuffer({"first", 16, 0});
  d->createBuffer({"second", 16, 0});
  auto e = d->popErrorScope();
  REQUIRE(e);
  REQUIRE(e->type == ErrorType::Validation);
  REQUIRE_THAT(e->message, Catch::Matchers::Contains("'first'"));
}

TEST_CASE("an error passes scopes of other filters to reach a matching one", "[errors]") {
  auto d = createDevice();
  d->pushErrorScope(ErrorFilter::Validation);
  d->pushErrorScope(ErrorFilter::OutOfMemory);
  auto b = d->createBuffer({"bad", 16, 0});
  REQUIRE_FALSE(b->valid());
  REQUIRE_FALSE(d->popErrorScope()); // out-of-memory scope saw nothing
  REQUIRE(d->popErrorScope());       // the validation scope caught it
  REQUIRE_THROWS_AS(d->popErrorScope(), std::logic_error);
}

TEST_CASE("oversized allocations are out-of-memory errors, not crashes", "[errors]") {
  auto d = createDevice();
  d->pushErrorScope(ErrorFilter::OutOfMemory);
  TextureDescriptor t;
  t.size = {16384, 16384, 256};
  t.format = TextureFormat::RGBA32Float;
  t.usage = TextureUsage::TextureBinding;
  REQUIRE_FALSE(d->createTexture(t)->valid());
  REQUIRE(d->popErrorScope());
}

TEST_CASE("without a scope, errors go to the uncaptured callback, else throw", "[errors]") {
  auto d = createDevice();
  REQUIRE_THROWS_AS(d->createBuffer({"x", 16, 0}), ValidationError);
  std::vector<Error> got;
  d->setUncapturedErrorCallback([&](const Error& e) { got.push_back(e); });
  REQUIRE_NOTHROW(d->createBuffer({"x", 16, 0}));
  REQUIRE(got.size() == 1);
}
