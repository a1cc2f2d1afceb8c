"""Live device clients (glove, Leap, Myo, camera) that deliver the file readers' types."""
