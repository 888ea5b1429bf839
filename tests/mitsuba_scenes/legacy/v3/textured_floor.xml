<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/textured_floor.xml in Mitsuba 3 syntax. -->
<scene version="3.0.0">
	<integrator type="direct">
		<integer name="shading_samples" value="2"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="45"/>
		<transform name="to_world">
			<lookat origin="0, 2, 4" target="0, 0.3, 0" up="0, 1, 0"/>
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

	<texture type="bitmap" id="tiles">
		<string name="filename" value="../../textures/rgb8.png"/>
		<string name="filter_type" value="bilinear"/>
		<string name="wrap_mode" value="repeat"/>
		<transform name="to_uv">
			<scale x="4" y="4"/>
			<translate x="0.25" y="0"/>
		</transform>
	</texture>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<ref name="reflectance" id="tiles"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0" y="0.6" z="0"/>
		<float name="radius" value="0.6"/>
		<bsdf type="diffuse">
			<texture type="checkerboard" name="reflectance">
				<rgb name="color0" value="0.8, 0.2, 0.1"/>
				<rgb name="color1" value="0.1, 0.2, 0.8"/>
				<transform name="to_uv">
					<scale x="8" y="4"/>
				</transform>
			</texture>
		</bsdf>
	</shape>

	<emitter type="directional">
		<vector name="direction" x="-0.3" y="-1" z="-0.5"/>
		<rgb name="irradiance" value="3"/>
	</emitter>
</scene>
