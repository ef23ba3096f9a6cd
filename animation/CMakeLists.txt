# animation/: key frames, clips and skinning math (no OpenGL, no UI).
