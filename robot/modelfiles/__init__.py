"""Model files: the visual forward models (fm), the inverse model (im), the correction model
(correction), and the field checks they share (fields)."""
