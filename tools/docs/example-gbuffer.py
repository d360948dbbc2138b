#!/usr/bin/env python3
# Writes a G-buffer folder (docs/GBUFFER.md) of an orthographic unit sphere with numpy:
#   tools/docs/example-gbuffer.py OUT_DIR && primshade shade OUT_DIR -s builtin:comic -o sphere.png
import numpy as np, sys, os
def write_pfm(path, img):
    img = np.asarray(img, dtype='<f4')
    h, w = img.shape[:2]
    with open(path, 'wb') as f:
        f.write(b'PF\n' if img.ndim == 3 else b'Pf\n')
        f.write(f'{w} {h}\n-1\n'.encode())
        f.write(np.ascontiguousarray(img[::-1]).tobytes())  # PFM rows run bottom to top

w, h = 320, 240
out = sys.argv[1]
os.makedirs(out, exist_ok=True)
# An orthographic sphere of radius 1 filling the frame: view space, +Y up, +Z toward the eye.
x = (np.arange(w) + 0.5) / w * 2 - 1
y = 1 - (np.arange(h) + 0.5) / h * 2
X, Y = np.meshgrid(x * w / h, y)
r2 = X**2 + Y**2
inside = r2 < 1
Z = np.sqrt(np.clip(1 - r2, 0, None))
N = np.dstack([X, Y, Z]) * inside[..., None]
write_pfm(os.path.join(out, 'normal.pfm'), N)
write_pfm(os.path.join(out, 'coverage.pfm'), inside.astype(np.float32))
write_pfm(os.path.join(out, 'curvature.pfm'), inside.astype(np.float32))  # a sphere: κ = 1
