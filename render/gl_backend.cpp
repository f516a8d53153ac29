#include "render/gl_backend.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <string>

#include "render/egl_context.h"

namespace hapsim::render {
namespace {

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec2 a_radii;
uniform vec2 u_size;
out vec4 v_color;
out vec2 v_uv;
out vec2 v_radii;
void main() {
  // picture pixels (y down) to clip space with y down too: the framebuffer holds the picture
  // upside down, so its first row (GL's bottom) is the picture's top and reads back in order
  gl_Position = vec4(a_pos.x / u_size.x * 2.0 - 1.0, a_pos.y / u_size.y * 2.0 - 1.0, 0.0, 1.0);
  v_color = a_color;
  v_uv = a_uv;
  v_radii = a_radii;
}
)";

// one program per mode: llvmpipe runs both sides of a branch, so a shared shader would sample a
// texture for every plain-coloured fragment
constexpr const char* kFragmentHead = R"(#version 330 core
in vec4 v_color;
in vec2 v_uv;
in vec2 v_radii;
uniform sampler2D u_tex;
out vec4 o_color;
)";
constexpr const char* kFragmentBody[] = {
    "void main() { o_color = v_color; }\n",
    "void main() { o_color = texture(u_tex, v_uv) * v_color; }\n",
    "void main() { o_color = vec4(v_color.rgb, v_color.a * texture(u_tex, v_uv).r); }\n",
    // v_uv: the offset from the centre (px); coverage ramps over one pixel at each radius
    "void main() {\n"
    "  float d = length(v_uv);\n"
    "  float a = clamp(v_radii.x - d + 0.5, 0.0, 1.0);\n"
    "  if (v_radii.y >= 0.0) a *= clamp(d - v_radii.y + 0.5, 0.0, 1.0);\n"
    "  if (a <= 0.0) discard;\n"
    "  o_color = vec4(v_color.rgb, v_color.a * a);\n"
    "}\n",
};
GLuint compile(GLenum kind, const char* src) {
  GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw RenderError(std::string("render: shader compile failed: ") + log);
  }
  return s;
}

}  // namespace

GlBackend::GlBackend() {
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
  for (int m = 0; m < kModes; ++m) {
    const GLuint fs =
        compile(GL_FRAGMENT_SHADER, (std::string(kFragmentHead) + kFragmentBody[m]).c_str());
    program_[m] = glCreateProgram();
    glAttachShader(program_[m], vs);
    glAttachShader(program_[m], fs);
    glLinkProgram(program_[m]);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program_[m], GL_LINK_STATUS, &ok);
    if (!ok) throw RenderError("render: shader link failed");
    u_size_[m] = glGetUniformLocation(program_[m], "u_size");
    u_tex_[m] = glGetUniformLocation(program_[m], "u_tex");
  }
  glDeleteShader(vs);
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, x)));
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, r)));
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, u)));
  glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, r_out)));
  for (GLuint i = 0; i < 4; ++i) glEnableVertexAttribArray(i);
}

GlBackend::~GlBackend() {
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
  for (GLuint p : program_) glDeleteProgram(p);
}

int GlBackend::supportedSamples(int requested) const {
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  return std::clamp(requested, 0, static_cast<int>(max_samples));
}

Framebuffer GlBackend::makeFramebuffer(int w, int h, int samples) {
  Framebuffer f;
  f.width = w, f.height = h, f.samples = samples;
  glGenFramebuffers(1, &f.fbo);
  glGenRenderbuffers(1, &f.renderbuffer);
  glBindRenderbuffer(GL_RENDERBUFFER, f.renderbuffer);
  if (samples > 0)
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
  else
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, f.fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, f.renderbuffer);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    deleteFramebuffer(f);
    throw RenderError("render: framebuffer " + std::to_string(w) + "x" + std::to_string(h) +
                      " incomplete");
  }
  return f;
}

void GlBackend::deleteFramebuffer(Framebuffer& f) {
  if (f.fbo) glDeleteFramebuffers(1, &f.fbo);
  if (f.renderbuffer) glDeleteRenderbuffers(1, &f.renderbuffer);
  f = Framebuffer{};
}

uint32_t GlBackend::makeTexture(int w, int h, Texels kind, const void* data) {
  const bool rgba = kind == Texels::kRgbaLinear;
  const GLint filter = kind == Texels::kAlphaNearest ? GL_NEAREST : GL_LINEAR;
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, rgba ? GL_RGBA8 : GL_R8, w, h, 0, rgba ? GL_RGBA : GL_RED,
               GL_UNSIGNED_BYTE, data);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

void GlBackend::updateAlphaTexture(uint32_t texture, int w, int h, const void* data) {
  glBindTexture(GL_TEXTURE_2D, texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, data);
}

void GlBackend::deleteTexture(uint32_t& texture) {
  if (texture) glDeleteTextures(1, &texture);
  texture = 0;
}

void GlBackend::beginPicture(int w, int h, const Color& clear) {
  glViewport(0, 0, w, h);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glClearColor(clear.r, clear.g, clear.b, 1.0f);
}

void GlBackend::bind(const Framebuffer& f) { glBindFramebuffer(GL_FRAMEBUFFER, f.fbo); }

void GlBackend::clear(const Framebuffer& f) {
  bind(f);
  glClear(GL_COLOR_BUFFER_BIT);
}

void GlBackend::copy(const Framebuffer& from, const Framebuffer& to, int x0, int y0, int x1,
                     int y1) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, from.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to.fbo);
  glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

void GlBackend::draw(const Batch& batch, int w, int h) {
  const auto& verts = batch.vertices();
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(Vertex)),
               verts.data(), GL_STREAM_DRAW);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(vao_);
  for (int m = 0; m < kModes; ++m) {
    glUseProgram(program_[m]);
    glUniform2f(u_size_[m], static_cast<float>(w), static_cast<float>(h));
    glUniform1i(u_tex_[m], 0);
  }
  for (const Command& c : batch.commands()) {
    if (c.count == 0) continue;
    glUseProgram(program_[static_cast<int>(c.mode)]);
    glBindTexture(GL_TEXTURE_2D, c.texture);
    glDrawArrays(GL_TRIANGLES, static_cast<GLint>(c.first), static_cast<GLsizei>(c.count));
  }
}

void GlBackend::drawClipped(const Batch& batch, int w, int h, const std::array<int, 4>& c) {
  // the picture is drawn upside down (see kVertexShader): its y is GL's
  glEnable(GL_SCISSOR_TEST);
  glScissor(c[0], c[1], std::max(0, c[2] - c[0]), std::max(0, c[3] - c[1]));
  draw(batch, w, h);
  glDisable(GL_SCISSOR_TEST);
}

void GlBackend::readback(const Framebuffer& f, Image& img) {
  // the picture is drawn upside down (row 0 at the top, see kVertexShader), so GL's bottom-up rows
  // read back straight into the image's top-down ones
  glBindFramebuffer(GL_READ_FRAMEBUFFER, f.fbo);
  img.width = f.width;
  img.height = f.height;
  const size_t pixels = static_cast<size_t>(f.width) * f.height;
  img.rgb.resize(3 * pixels);
  // RGBA reads back as a copy of the framebuffer; Mesa repacks GL_RGB pixel by pixel
  rgba_.resize(4 * pixels);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, f.width, f.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
  dropAlpha(rgba_.data(), pixels, img.rgb.data());
  if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
    char b[64];
    std::snprintf(b, sizeof b, "render: OpenGL error 0x%x", err);
    throw RenderError(b);
  }
}

}  // namespace hapsim::render
