#include "render/headless.hpp"

namespace granular::render {

Headless::Headless(int width, int height)
    : target_(std::make_unique<OffscreenTarget>(context_.gl(), width, height)),
      renderer_(std::make_unique<Renderer>(context_.gl())) {}

void Headless::draw(const Snapshot& s, const RenderOptions& options) {
  target_->bind();
  renderer_->draw(s, options, target_->width(), target_->height());
  context_.gl().Finish();
}

Image Headless::render(const Snapshot& s, const RenderOptions& options) {
  target_->bind();
  renderer_->draw(s, options, target_->width(), target_->height());
  return target_->read();
}

Image Headless::render(const DrawList& list) {
  target_->bind();
  renderer_->submit(list);
  return target_->read();
}

}  // namespace granular::render
