<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/coating.xml in Mitsuba 3 syntax: each coating over a diffuse base as a plastic (the
     rough one with Mitsuba 0.6's coating's default index, BK7). -->
<scene version="3.0.0">
	<integrator type="sppm">
		<integer name="max_depth" value="6"/>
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

	<bsdf type="diffuse" id="terracotta">
		<rgb name="reflectance" value="0.6, 0.3, 0.15"/>
	</bsdf>

	<shape type="sphere">
		<point name="center" x="-0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="plastic">
			<float name="int_ior" value="1.5"/>
			<rgb name="specular_reflectance" value="0.9"/>
			<rgb name="diffuse_reflectance" value="0.2, 0.5, 0.3"/>
		</bsdf>
	</shape>

	<shape type="sphere">
		<point name="center" x="0.6" y="0.5" z="0"/>
		<float name="radius" value="0.5"/>
		<bsdf type="roughplastic">
			<string name="distribution" value="ggx"/>
			<float name="alpha" value="0.2"/>
			<rgb name="diffuse_reflectance" value="0.6, 0.3, 0.15"/>
			<string name="int_ior" value="bk7"/>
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
		<point name="position" x="0" y="3" z="2"/>
		<rgb name="intensity" value="10"/>
	</emitter>
</scene>
