#include "sim/render/renderer.h"

#include <GL/gl.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/render/font.h"

namespace naowalk::render {
namespace {

using naowalk::sim::SceneShape;
using naowalk::sim::SceneSnapshot;
using naowalk::sim::ShapeKind;
using Vec3 = std::array<double, 3>;

constexpr double kPi = 3.14159265358979323846;

// Mesh resolution: more slices look rounder and cost more triangles per shape. 24 x 16
// keeps a 0.065 m head round at 640x480 from 1.5 m.
constexpr int kSlices = 24;
constexpr int kStacks = 16;

// Field (SimSpark 30 x 20 m), its line width and the ground around it, metres.
constexpr double kFieldHalfLength_m = 15.0;
constexpr double kFieldHalfWidth_m = 10.0;
constexpr double kCentreCircleRadius_m = 2.0;
constexpr double kLineWidth_m = 0.05;
constexpr double kGroundHalfExtent_m = 100.0;

// Nao foot sole, metres, for the planned-foothold rectangles.
constexpr double kFootLength_m = 0.16;
constexpr double kFootWidth_m = 0.08;
constexpr double kSupportRingRadius_m = 0.11;

// Heights of the ground overlays above z = 0, metres; drawn in painter's order, so these
// only matter for the look from a low camera.
constexpr double kOverlayLift_m = 0.002;

void Colour(const std::array<uint8_t, 3>& rgb, uint8_t alpha = 255) { glColor4ub(rgb[0], rgb[1], rgb[2], alpha); }

// Owns an OSMesa context (RAII).
class OsMesaContext {
 public:
  OsMesaContext() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           8,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr) {
      throw std::runtime_error(
          "render: OSMesa: cannot create an RGBA context with 24-bit depth and 8-bit "
          "stencil (OSMesaCreateContextAttribs returned null)");
    }
  }
  ~OsMesaContext() {
    // Unbind first: Mesa keeps the framebuffer of a context that is destroyed while current.
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
  }
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;
  OSMesaContext get() const { return context_; }

 private:
  OSMesaContext context_ = nullptr;
};

// Column-major rotation-translation of a shape: R(q_WS), then p_WS.
std::array<double, 16> ShapePose(const SceneShape& shape) {
  double w = shape.q_WS[0], x = shape.q_WS[1], y = shape.q_WS[2], z = shape.q_WS[3];
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (n > 0.0 && std::isfinite(n)) {
    w /= n, x /= n, y /= n, z /= n;
  } else {
    w = 1.0, x = y = z = 0.0;
  }
  const Vec3& p = shape.p_WS;
  return {1 - 2 * (y * y + z * z),
          2 * (x * y + w * z),
          2 * (x * z - w * y),
          0.0,
          2 * (x * y - w * z),
          1 - 2 * (x * x + z * z),
          2 * (y * z + w * x),
          0.0,
          2 * (x * z + w * y),
          2 * (y * z - w * x),
          1 - 2 * (x * x + y * y),
          0.0,
          p[0],
          p[1],
          p[2],
          1.0};
}

// Projects world points along the sun direction onto z = 0 (column-major):
// p' = p - (p_z / l_z) l.
std::array<double, 16> ShadowMatrix() {
  const Vec3& l = kSunDirection_W;
  return {1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -l[0] / l[2], -l[1] / l[2], 0.0, 0.0, 0.0, 0.0, 0.0, 1.0};
}

// Flat ring on z = height around (x, y), as a triangle strip.
void Ring(double x, double y, double height, double inner, double outer) {
  glBegin(GL_TRIANGLE_STRIP);
  for (int i = 0; i <= 64; ++i) {
    const double a = 2.0 * kPi * i / 64;
    glVertex3d(x + inner * std::cos(a), y + inner * std::sin(a), height);
    glVertex3d(x + outer * std::cos(a), y + outer * std::sin(a), height);
  }
  glEnd();
}

// Axis-aligned flat rectangle on z = height.
void FlatRect(double x0, double y0, double x1, double y1, double height) {
  glBegin(GL_QUADS);
  glVertex3d(x0, y0, height);
  glVertex3d(x1, y0, height);
  glVertex3d(x1, y1, height);
  glVertex3d(x0, y1, height);
  glEnd();
}

}  // namespace

struct Renderer::Impl {
  // The colour buffer is declared first so that it outlives the context drawing into it.
  std::vector<uint8_t> rgba;  // OSMesa colour buffer, bottom row first
  OsMesaContext context;
  GLuint lists = 0;  // display lists, indexed by Mesh

  enum Mesh { kBoxMesh, kSphereMesh, kClosedCylinderMesh, kOpenCylinderMesh, kHemisphereMesh, kMeshCount };

  Impl(int width, int height) : rgba(static_cast<size_t>(width) * height * 4) {
    MakeCurrent(width, height);
    lists = glGenLists(kMeshCount);
    if (lists == 0) throw std::runtime_error("render: OpenGL: glGenLists failed");
    BuildMeshes();
  }

  void MakeCurrent(int width, int height) {
    if (!OSMesaMakeCurrent(context.get(), rgba.data(), GL_UNSIGNED_BYTE, width, height)) {
      throw std::runtime_error("render: OSMesa: cannot make the context current (" + std::to_string(width) + "x" +
                               std::to_string(height) + ")");
    }
  }

  // Unit meshes: box of edge 1, sphere and hemisphere (z >= 0) of radius 1, cylinders of
  // radius 1 and length 1 along z, all centred at the origin.
  void BuildMeshes() {
    glNewList(lists + kBoxMesh, GL_COMPILE);
    glBegin(GL_QUADS);
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {-1.0, 1.0}) {
        const int u = (axis + 1) % 3;
        const int v = (axis + 2) % 3;
        double n[3] = {0, 0, 0};
        n[axis] = sign;
        glNormal3dv(n);
        const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (int k = 0; k < 4; ++k) {
          const int c = sign > 0 ? k : 3 - k;  // counter-clockwise seen from outside
          double p[3];
          p[axis] = 0.5 * sign;
          p[u] = 0.5 * corners[c][0];
          p[v] = 0.5 * corners[c][1];
          glVertex3dv(p);
        }
      }
    }
    glEnd();
    glEndList();

    glNewList(lists + kSphereMesh, GL_COMPILE);
    SphereBand(-0.5 * kPi, 0.5 * kPi, kStacks);
    glEndList();

    glNewList(lists + kHemisphereMesh, GL_COMPILE);
    SphereBand(0.0, 0.5 * kPi, kStacks / 2);
    glEndList();

    glNewList(lists + kOpenCylinderMesh, GL_COMPILE);
    CylinderSide();
    glEndList();

    glNewList(lists + kClosedCylinderMesh, GL_COMPILE);
    CylinderSide();
    for (double sign : {-1.0, 1.0}) {
      glNormal3d(0.0, 0.0, sign);
      glBegin(GL_TRIANGLE_FAN);
      glVertex3d(0.0, 0.0, 0.5 * sign);
      for (int i = 0; i <= kSlices; ++i) {
        const double a = sign * 2.0 * kPi * i / kSlices;
        glVertex3d(std::cos(a), std::sin(a), 0.5 * sign);
      }
      glEnd();
    }
    glEndList();
  }

  // Latitude band [lat0, lat1] of the unit sphere; normals equal positions.
  static void SphereBand(double lat0, double lat1, int stacks) {
    for (int j = 0; j < stacks; ++j) {
      const double a0 = lat0 + (lat1 - lat0) * j / stacks;
      const double a1 = lat0 + (lat1 - lat0) * (j + 1) / stacks;
      glBegin(GL_QUAD_STRIP);
      for (int i = 0; i <= kSlices; ++i) {
        const double b = 2.0 * kPi * i / kSlices;
        for (double a : {a1, a0}) {
          const double p[3] = {std::cos(a) * std::cos(b), std::cos(a) * std::sin(b), std::sin(a)};
          glNormal3dv(p);
          glVertex3dv(p);
        }
      }
      glEnd();
    }
  }

  static void CylinderSide() {
    glBegin(GL_QUAD_STRIP);
    for (int i = 0; i <= kSlices; ++i) {
      const double a = 2.0 * kPi * i / kSlices;
      glNormal3d(std::cos(a), std::sin(a), 0.0);
      glVertex3d(std::cos(a), std::sin(a), 0.5);
      glVertex3d(std::cos(a), std::sin(a), -0.5);
    }
    glEnd();
  }

  // Draws one shape in the current modelview (lit or as a shadow, per caller state).
  void DrawShape(const SceneShape& shape) const {
    const double sx = std::max(shape.size[0], 0.0);
    const double sy = std::max(shape.size[1], 0.0);
    const double sz = std::max(shape.size[2], 0.0);
    glPushMatrix();
    const std::array<double, 16> pose = ShapePose(shape);
    glMultMatrixd(pose.data());
    switch (shape.kind) {
      case ShapeKind::kBox:
        glScaled(sx, sy, sz);
        glCallList(lists + kBoxMesh);
        break;
      case ShapeKind::kSphere:
        glScaled(sx, sx, sx);
        glCallList(lists + kSphereMesh);
        break;
      case ShapeKind::kCylinder:
        glScaled(sx, sx, sy);
        glCallList(lists + kClosedCylinderMesh);
        break;
      case ShapeKind::kCapsule:
        for (double sign : {-1.0, 1.0}) {
          glPushMatrix();
          glTranslated(0.0, 0.0, 0.5 * sy * sign);
          if (sign < 0) glRotated(180.0, 1.0, 0.0, 0.0);
          glScaled(sx, sx, sx);
          glCallList(lists + kHemisphereMesh);
          glPopMatrix();
        }
        glScaled(sx, sx, sy);
        glCallList(lists + kOpenCylinderMesh);
        break;
    }
    glPopMatrix();
  }
};

Renderer::Renderer(const RenderOptions& options) : options_(options) {
  ValidateRenderOptions(options_);
  impl_ = std::make_unique<Impl>(options_.width, options_.height);
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

CameraPose Renderer::Camera(const SceneSnapshot& scene) const { return ComputeCameraPose(options_, scene); }

Image Renderer::Render(const SceneSnapshot& scene) {
  if (!impl_) throw std::logic_error("render: Render called on a moved-from Renderer");
  const int w = options_.width;
  const int h = options_.height;
  impl_->MakeCurrent(w, h);

  // Fixed state, set every frame so that nothing carries over between frames.
  glViewport(0, 0, w, h);
  glDisable(GL_DITHER);
  glDisable(GL_CULL_FACE);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
  glHint(GL_PERSPECTIVE_CORRECTION_HINT, GL_NICEST);
  glClearColor(kSkyRgb[0] / 255.0f, kSkyRgb[1] / 255.0f, kSkyRgb[2] / 255.0f, 1.0f);
  glClearDepth(1.0);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);

  const CameraPose pose = Camera(scene);
  const Matrix4 projection = ProjectionMatrix(options_.fov_deg, w, h);
  const Matrix4 view = ViewMatrix(pose);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(projection.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view.data());

  // Ground, painter's order without depth test: surround, field, grid, white lines.
  glDisable(GL_LIGHTING);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  Colour({52, 110, 52});
  FlatRect(-kGroundHalfExtent_m, -kGroundHalfExtent_m, kGroundHalfExtent_m, kGroundHalfExtent_m, 0.0);
  Colour({62, 150, 62});
  FlatRect(-kFieldHalfLength_m, -kFieldHalfWidth_m, kFieldHalfLength_m, kFieldHalfWidth_m, 0.0);
  Colour({78, 166, 78});
  glLineWidth(1.0f);
  glBegin(GL_LINES);
  for (int i = -static_cast<int>(kFieldHalfLength_m); i <= kFieldHalfLength_m; ++i) {
    glVertex3d(i, -kFieldHalfWidth_m, 0.0);
    glVertex3d(i, kFieldHalfWidth_m, 0.0);
  }
  for (int i = -static_cast<int>(kFieldHalfWidth_m); i <= kFieldHalfWidth_m; ++i) {
    glVertex3d(-kFieldHalfLength_m, i, 0.0);
    glVertex3d(kFieldHalfLength_m, i, 0.0);
  }
  glEnd();
  Colour({245, 245, 245});
  const double half = 0.5 * kLineWidth_m;
  const double fx = kFieldHalfLength_m;
  const double fy = kFieldHalfWidth_m;
  FlatRect(-fx - half, -fy - half, fx + half, -fy + half, 0.0);
  FlatRect(-fx - half, fy - half, fx + half, fy + half, 0.0);
  FlatRect(-fx - half, -fy - half, -fx + half, fy + half, 0.0);
  FlatRect(fx - half, -fy - half, fx + half, fy + half, 0.0);
  FlatRect(-half, -fy, half, fy, 0.0);
  Ring(0.0, 0.0, 0.0, kCentreCircleRadius_m - half, kCentreCircleRadius_m + half);

  // Shadows: every shape flattened onto z = 0 along the sun; the stencil darkens each
  // pixel once where shadows overlap.
  glEnable(GL_BLEND);
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_EQUAL, 0, 0xff);
  glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  glColor4ub(0, 0, 0, 110);
  glPushMatrix();
  const std::array<double, 16> shadow = ShadowMatrix();
  glMultMatrixd(shadow.data());
  for (const SceneShape& shape : scene.shapes) impl_->DrawShape(shape);
  glPopMatrix();
  glDisable(GL_STENCIL_TEST);

  // Ground overlays: footholds, ZMP trace, support-foot ring.
  const naowalk::sim::SceneOverlay& overlay = scene.overlay;
  if (options_.draw_overlays) {
    glLineWidth(2.0f);
    for (const std::array<double, 3>& foothold : overlay.planned_footholds) {
      glPushMatrix();
      glTranslated(foothold[0], foothold[1], kOverlayLift_m);
      glRotated(foothold[2] * 180.0 / kPi, 0.0, 0.0, 1.0);
      const double hx = 0.5 * kFootLength_m;
      const double hy = 0.5 * kFootWidth_m;
      Colour({0, 220, 230}, 70);
      FlatRect(-hx, -hy, hx, hy, 0.0);
      Colour({0, 220, 230});
      glBegin(GL_LINE_LOOP);
      glVertex3d(-hx, -hy, 0.0);
      glVertex3d(hx, -hy, 0.0);
      glVertex3d(hx, hy, 0.0);
      glVertex3d(-hx, hy, 0.0);
      glEnd();
      glPopMatrix();
    }
    Colour({230, 40, 40});
    glBegin(GL_LINE_STRIP);
    for (const std::array<double, 3>& p : overlay.zmp_trace) {
      glVertex3d(p[0], p[1], p[2] + 2.0 * kOverlayLift_m);
    }
    glEnd();
    if (overlay.support_foot == 0 || overlay.support_foot == 1) {
      Colour({250, 220, 30});
      const Vec3& s = overlay.support_foot_p_W;
      Ring(s[0], s[1], 3.0 * kOverlayLift_m, kSupportRingRadius_m - 0.012, kSupportRingRadius_m);
    }
  }

  // Depth of the ground (colour masked), so shapes below z = 0 are hidden.
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  FlatRect(-kGroundHalfExtent_m, -kGroundHalfExtent_m, kGroundHalfExtent_m, kGroundHalfExtent_m, 0.0);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);

  // Robot, lit by the sun (directional light, set in world coordinates).
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  const GLfloat sun[4] = {static_cast<GLfloat>(kSunDirection_W[0]), static_cast<GLfloat>(kSunDirection_W[1]),
                          static_cast<GLfloat>(kSunDirection_W[2]), 0.0f};
  const GLfloat ambient[4] = {0.45f, 0.45f, 0.47f, 1.0f};
  const GLfloat diffuse[4] = {0.62f, 0.62f, 0.60f, 1.0f};
  const GLfloat none[4] = {0.0f, 0.0f, 0.0f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, sun);
  glLightfv(GL_LIGHT0, GL_AMBIENT, none);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, none);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  for (const SceneShape& shape : scene.shapes) {
    const int part = static_cast<int>(shape.part);
    Colour(kBodyPartRgb[part >= 0 && part < 6 ? part : 5]);
    impl_->DrawShape(shape);
  }
  glDisable(GL_COLOR_MATERIAL);
  glDisable(GL_LIGHTING);

  // COM trace on top of everything in 3-D, so it stays visible inside the torso.
  glDisable(GL_DEPTH_TEST);
  if (options_.draw_overlays && !overlay.com_trace.empty()) {
    glLineWidth(2.0f);
    Colour({30, 60, 230});
    glBegin(GL_LINE_STRIP);
    for (const std::array<double, 3>& p : overlay.com_trace) glVertex3d(p[0], p[1], p[2]);
    glEnd();
  }

  // HUD in pixel coordinates, y down: a dark panel and white 5x7 text.
  if (options_.draw_hud) {
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0.0, w, h, 0.0, -1.0, 1.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    const std::string text = HudText(scene);
    const int cell = HudCellPx(h);
    const int x0 = kHudOriginPx;
    const int y0 = kHudOriginPx;
    const int pad = 2 * cell;
    glEnable(GL_BLEND);
    glColor4ub(0, 0, 0, 140);
    glBegin(GL_QUADS);
    const int x1 = x0 + static_cast<int>(text.size()) * kGlyphAdvance * cell - cell;
    const int y1 = y0 + kGlyphHeight * cell;
    glVertex2i(x0 - pad, y0 - pad);
    glVertex2i(x1 + pad, y0 - pad);
    glVertex2i(x1 + pad, y1 + pad);
    glVertex2i(x0 - pad, y1 + pad);
    glEnd();
    glDisable(GL_BLEND);
    glColor3ub(255, 255, 255);
    glBegin(GL_QUADS);
    for (size_t i = 0; i < text.size(); ++i) {
      const Glyph& glyph = GlyphFor(text[i]);
      const int gx = x0 + static_cast<int>(i) * kGlyphAdvance * cell;
      for (int row = 0; row < kGlyphHeight; ++row) {
        for (int col = 0; col < kGlyphWidth; ++col) {
          if (((glyph[row] >> (kGlyphWidth - 1 - col)) & 1) == 0) continue;
          const int px = gx + col * cell;
          const int py = y0 + row * cell;
          glVertex2i(px, py);
          glVertex2i(px + cell, py);
          glVertex2i(px + cell, py + cell);
          glVertex2i(px, py + cell);
        }
      }
    }
    glEnd();
  }

  // Read back as tightly packed RGB and flip to top row first.
  glFinish();
  Image image;
  image.width = w;
  image.height = h;
  image.rgb.resize(static_cast<size_t>(w) * h * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, image.rgb.data());
  const size_t stride = static_cast<size_t>(w) * 3;
  for (int row = 0; row < h / 2; ++row) {
    std::swap_ranges(image.rgb.begin() + row * stride, image.rgb.begin() + (row + 1) * stride,
                     image.rgb.begin() + (h - 1 - row) * stride);
  }
  return image;
}

}  // namespace naowalk::render
