// Holds the precompiled LibTorch header that the other targets reuse.
