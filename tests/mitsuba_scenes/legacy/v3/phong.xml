<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/phong.xml in Mitsuba 3 syntax: the Phong BSDF as caustic reads it (a blend of a
     diffuse and a Beckmann mirror of alpha √(2 / (30 + 2)) = 0.25), the rough diffuse floor as
     a Lambertian one. -->
<scene version="3.0.0">
	<integrator type="ptracer">
		<integer name="max_depth" value="5"/>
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
		<bsdf type="blendbsdf">
			<float name="weight" value="0.5"/>
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.5"/>
			</bsdf>
			<bsdf type="roughconductor">
				<string name="distribution" value="beckmann"/>
				<float name="alpha" value="0.25"/>
				<string name="material" value="none"/>
				<rgb name="specular_reflectance" value="0.5"/>
			</bsdf>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="twosided">
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.5, 0.45, 0.4"/>
			</bsdf>
		</bsdf>
	</shape>

	<emitter type="spot">
		<transform name="to_world">
			<lookat origin="0, 3, 1" target="0, 0, 0"/>
		</transform>
		<rgb name="intensity" value="20"/>
		<float name="cutoff_angle" value="30"/>
		<float name="beam_width" value="20"/>
	</emitter>
</scene>
