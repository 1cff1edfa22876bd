int8 MODE_VELOCITY=0
int8 MODE_PWM=1
int8 MODE_EFFORT=2
int8 MODE_NONE=-1
int8 mode
int8 LEFT=0
int8 RIGHT=1
float32[2] drivers
