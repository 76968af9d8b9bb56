fps: 24
channels:
  AU1:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0.9}
    - {frame: 54, value: 0.9}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU2_L:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0.85}
    - {frame: 54, value: 0.85}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU2_R:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0.8}
    - {frame: 54, value: 0.8}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU5_L:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0.7}
    - {frame: 54, value: 0.7}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU5_R:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0.68}
    - {frame: 54, value: 0.68}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU26:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0.45}
    - {frame: 54, value: 0.45}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0.1}
    - {frame: 126, value: 0.1}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU22:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0.15}
    - {frame: 54, value: 0.15}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU4_L:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0.85}
    - {frame: 90, value: 0.85}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0.25}
    - {frame: 162, value: 0.25}
    - {frame: 180, value: 0.4}
    - {frame: 198, value: 0.4}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU4_R:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0.8}
    - {frame: 90, value: 0.8}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0.25}
    - {frame: 162, value: 0.25}
    - {frame: 180, value: 0.35}
    - {frame: 198, value: 0.35}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU9:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0.2}
    - {frame: 90, value: 0.2}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU15_L:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0.6}
    - {frame: 90, value: 0.6}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0.2}
    - {frame: 198, value: 0.2}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU15_R:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0.55}
    - {frame: 90, value: 0.55}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0.2}
    - {frame: 198, value: 0.2}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU17:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0.4}
    - {frame: 90, value: 0.4}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0.3}
    - {frame: 198, value: 0.3}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU20:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0.25}
    - {frame: 90, value: 0.25}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU7_L:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0.2}
    - {frame: 90, value: 0.2}
    - {frame: 108, value: 0.3}
    - {frame: 126, value: 0.3}
    - {frame: 144, value: 0.8}
    - {frame: 162, value: 0.8}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU7_R:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0.2}
    - {frame: 90, value: 0.2}
    - {frame: 108, value: 0.25}
    - {frame: 126, value: 0.25}
    - {frame: 144, value: 0.75}
    - {frame: 162, value: 0.75}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU6_L:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0.5}
    - {frame: 126, value: 0.5}
    - {frame: 144, value: 0.4}
    - {frame: 162, value: 0.4}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU6_R:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0.45}
    - {frame: 126, value: 0.45}
    - {frame: 144, value: 0.35}
    - {frame: 162, value: 0.35}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU12_L:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0.85}
    - {frame: 126, value: 0.85}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU12_R:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0.8}
    - {frame: 126, value: 0.8}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU18:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0.4}
    - {frame: 162, value: 0.4}
    - {frame: 180, value: 0}
    - {frame: 198, value: 0}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU9_L:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0.75}
    - {frame: 198, value: 0.75}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU9_R:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0.7}
    - {frame: 198, value: 0.7}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU10_L:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0.6}
    - {frame: 198, value: 0.6}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
  AU10_R:
    keys:
    - {frame: 0, value: 0}
    - {frame: 18, value: 0}
    - {frame: 36, value: 0}
    - {frame: 54, value: 0}
    - {frame: 72, value: 0}
    - {frame: 90, value: 0}
    - {frame: 108, value: 0}
    - {frame: 126, value: 0}
    - {frame: 144, value: 0}
    - {frame: 162, value: 0}
    - {frame: 180, value: 0.55}
    - {frame: 198, value: 0.55}
    - {frame: 222, value: 0}
    - {frame: 240, value: 0}
