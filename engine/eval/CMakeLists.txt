# engine/eval
