<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/spot_bump.xml in Mitsuba 3 syntax. -->
<scene version="3.0.0">
	<integrator type="path">
		<integer name="max_depth" value="4"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="to_world">
			<lookat origin="0, 1.5, 3.5" target="0, 0.3, 0" up="0, 1, 0"/>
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

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="2"/>
		</transform>
		<bsdf type="bumpmap">
			<texture type="bitmap">
				<string name="filename" value="../../textures/heights8.png"/>
				<string name="filter_type" value="nearest"/>
			</texture>
			<float name="scale" value="0.5"/>
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.2, 0.3, 0.4"/>
			</bsdf>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0" y="0.4" z="0"/>
		<float name="radius" value="0.4"/>
		<bsdf type="mask">
			<float name="opacity" value="0.6"/>
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.2, 0.4, 0.6"/>
			</bsdf>
		</bsdf>
	</shape>

	<emitter type="spot">
		<transform name="to_world">
			<lookat origin="1, 3, 1" target="0, 0, 0"/>
		</transform>
		<rgb name="intensity" value="30"/>
		<float name="cutoff_angle" value="25"/>
	</emitter>
</scene>
