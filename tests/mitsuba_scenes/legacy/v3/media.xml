<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/media.xml in Mitsuba 3 syntax, without the media that change nothing. -->
<scene version="3.0.0">
	<integrator type="volpath">
		<integer name="max_depth" value="8"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="to_world">
			<lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<shape type="sphere">
		<point name="center" x="0" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="dielectric">
			<string name="int_ior" value="water"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse"/>
	</shape>

	<emitter type="point">
		<point name="position" x="0" y="3" z="1"/>
		<rgb name="intensity" value="10"/>
	</emitter>
</scene>
