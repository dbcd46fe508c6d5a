history: 2.5
learning_rate: .nan
model_width: 8
open_size: 5            # good
